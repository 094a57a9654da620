# opencv_test_stereoview: GoogleTest (OpenCV's ts module is not shipped by Debian).
find_package(GTest REQUIRED)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ocl/*.cpp)
add_executable(opencv_test_stereoview ${test_sources})
target_include_directories(opencv_test_stereoview PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR})
target_link_libraries(opencv_test_stereoview PRIVATE opencv_stereoview stereoview_imageio opencv_calib3d GTest::GTest)
# Middlebury scenes: ../shared/data/middlebury beside the checkout, or $STEREOVIEW_DATA.
target_compile_definitions(opencv_test_stereoview PRIVATE
  STEREOVIEW_DEFAULT_DATA="${PROJECT_SOURCE_DIR}/../shared/data/middlebury"
  STEREOVIEW_BUNDLED_DATA="${PROJECT_SOURCE_DIR}/data")

include(GoogleTest)
# OPENCV_OPENCL_DEVICE=:CPU: lets OpenCV use PoCL (it ignores CPU devices otherwise), so the
# UMat tests really run the kernels; test/ocl checks that they did.
gtest_discover_tests(opencv_test_stereoview
  PROPERTIES ENVIRONMENT "OPENCV_OPENCL_DEVICE=:CPU:" TIMEOUT 600
  DISCOVERY_TIMEOUT 60)

# Every compiled CPU variant (issue 14): opencv_test_stereoview above runs the best one this CPU
# has; these runs lower it with OpenCV's OPENCV_CPU_DISABLE, so that the CPU tests (the
# bit-identity of the fused sweeps and plain chains, the stages, the extremes, the chain
# against the baseline in test_cpu_dispatch.cpp: every test but the OpenCL and Middlebury
# ones, 170 cases in 8 s) also run on AVX2 where the CPU has AVX-512, and on the baseline.
# OpenCV's feature names: AVX512-SKX, AVX2.
set(_cpu_tests "-OCL*:*OCL_*:Validation_UMat*:Scenes/*")
if("AVX512_SKX" IN_LIST STEREOVIEW_DISPATCH_MODES)
  add_test(NAME cpu_path_avx2 COMMAND opencv_test_stereoview --gtest_filter=${_cpu_tests})
  set_tests_properties(cpu_path_avx2 PROPERTIES ENVIRONMENT "OPENCV_CPU_DISABLE=AVX512-SKX" TIMEOUT 900)
endif()
if(STEREOVIEW_DISPATCH_MODES)
  add_test(NAME cpu_path_baseline COMMAND opencv_test_stereoview --gtest_filter=${_cpu_tests})
  set_tests_properties(cpu_path_baseline PROPERTIES ENVIRONMENT "OPENCV_CPU_DISABLE=AVX512-SKX,AVX2" TIMEOUT 900)
endif()

# Install the library into a scratch prefix and build a downstream project against it.
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_BINARY_DIR}/consumer-test -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)

# The samples reject zero-byte, truncated and corrupt images and unreadable paths cleanly.
if(TARGET stereoview_synthesize)
  set(_bad_files_args $<TARGET_FILE:stereoview_synthesize>)
  if(TARGET stereoview_disparity)
    list(APPEND _bad_files_args $<TARGET_FILE:stereoview_disparity>)
  endif()
  add_test(NAME samples_bad_files COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/samples_bad_files.sh ${_bad_files_args})
  # --device opencl: the sample's UMat path on PoCL gives the CPU path's picture.
  add_test(NAME sample_device_opencl
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sample_device.sh $<TARGET_FILE:stereoview_synthesize>)
  set_tests_properties(sample_device_opencl PROPERTIES ENVIRONMENT "OPENCV_OPENCL_DEVICE=:CPU:")
endif()
