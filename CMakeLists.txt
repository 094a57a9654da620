# stereoview: real-time stereo-based view synthesis (Rogmans et al. 2009) for OpenCV.
#
# Two ways in:
#  * standalone (the main part of this file): against an installed OpenCV 4.x (Debian 12: 4.6),
#    GoogleTest and Google Benchmark;
#  * inside OpenCV's tree (-DOPENCV_EXTRA_MODULES_PATH, as in opencv_contrib): OpenCV's build
#    defines ocv_define_module and this branch makes an ordinary OpenCV module: OpenCV's
#    cl2cpp, CPU dispatch, opencv_ts tests, perf framework and Python bindings.
#    Tested by scripts/contrib_build.sh and scripts/contrib_test.sh (.ci/run runs both).
# The sources are the same; the differences are this branch, test/test_precomp.hpp and
# perf/perf_precomp.hpp.
if(COMMAND ocv_define_module)
  set(the_description "Real-time stereo-based view synthesis")
  # The fused AVX2 sweep: OpenCV compiles it for its baseline (a stub) and with its AVX2 flags,
  # and CV_CPU_DISPATCH picks the variant at run time; no CPU flags are set here.
  ocv_add_dispatched_file(plane_sweep_fused AVX2)
  # ocv_define_module(stereoview ...) spelled out: its ocv_add_accuracy_tests() and
  # ocv_add_perf_tests() would glob test/ and perf/ recursively (test/fuzz, test/consumer and
  # the Google Benchmark driver included); here they get the files the in-tree binaries
  # build, with the image readers on imgcodecs instead of OpenImageIO.
  file(GLOB _stereoview_test_files
       ${CMAKE_CURRENT_LIST_DIR}/test/*.cpp ${CMAKE_CURRENT_LIST_DIR}/test/ocl/*.cpp
       ${CMAKE_CURRENT_LIST_DIR}/test/*.hpp ${CMAKE_CURRENT_LIST_DIR}/test/ocl/*.hpp)
  # Every benchmark but perf_main.cpp (Google Benchmark's driver; OpenCV's main is in perf_scenes.cpp).
  file(GLOB _stereoview_perf_files
       ${CMAKE_CURRENT_LIST_DIR}/perf/*.cpp ${CMAKE_CURRENT_LIST_DIR}/perf/opencl/*.cpp ${CMAKE_CURRENT_LIST_DIR}/perf/*.hpp)
  list(FILTER _stereoview_perf_files EXCLUDE REGEX "/perf_main\\.cpp$")
  set(_stereoview_imageio ${CMAKE_CURRENT_LIST_DIR}/samples/common/image_io_imgcodecs.cpp)
  ocv_add_module(stereoview opencv_core opencv_imgproc opencv_calib3d WRAP python)
  ocv_glob_module_sources()
  ocv_module_include_directories()
  ocv_create_module()
  ocv_add_accuracy_tests(FILES Src ${_stereoview_test_files} ${_stereoview_imageio})
  ocv_add_perf_tests(FILES Src ${_stereoview_perf_files} ${_stereoview_imageio})
  # The clone itself, not the link to it that OPENCV_EXTRA_MODULES_PATH may hold.
  get_filename_component(_stereoview_root "${CMAKE_CURRENT_LIST_DIR}" REALPATH)
  foreach(t opencv_test_stereoview opencv_perf_stereoview)
    if(TARGET ${t})
      # Internal headers (tests drive stages directly), the generated kernels header, the
      # image readers; the data as in the standalone build (test/CMakeLists.txt).
      ocv_target_include_directories(${t} ${CMAKE_CURRENT_LIST_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}
                                     ${CMAKE_CURRENT_LIST_DIR}/samples/common ${CMAKE_CURRENT_LIST_DIR}/test
                                     ${CMAKE_CURRENT_LIST_DIR}/perf)
      target_compile_definitions(${t} PRIVATE
        STEREOVIEW_DEFAULT_DATA="${_stereoview_root}/../shared/data/middlebury"
        STEREOVIEW_BUNDLED_DATA="${_stereoview_root}/data")
    endif()
  endforeach()
  return()
endif()

cmake_minimum_required(VERSION 3.16)
project(stereoview VERSION 0.1.0 LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(CTest)

option(STEREOVIEW_BUILD_TESTS "Build opencv_test_stereoview" ON)
option(STEREOVIEW_BUILD_PERF "Build opencv_perf_stereoview (Google Benchmark)" ON)
option(STEREOVIEW_BUILD_SAMPLES "Build the samples (need OpenImageIO)" ON)
option(STEREOVIEW_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(STEREOVIEW_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
set(STEREOVIEW_CPU_BASELINE "AVX2" CACHE STRING "Instruction set of the CPU path: AVX2 (with FMA), SSE4_2, or NATIVE")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)

set(STEREOVIEW_SIMD_DEFINITIONS "")
if(STEREOVIEW_CPU_BASELINE STREQUAL "AVX2")
  set(STEREOVIEW_CPU_FLAGS -mavx2 -mfma -mf16c -mpopcnt -msse4.2)
  # Outside OpenCV's own build its headers enable only the 128-bit universal intrinsics
  # (cv_cpu_dispatch.h's compatibility branch). Declaring the instruction sets we compile for
  # selects intrin.hpp's 256-bit AVX2 backend: v_float32 has 8 lanes. Applied to every target
  # of this project that includes the internal headers, so all agree on the vector types.
  option(STEREOVIEW_SIMD256 "Use OpenCV's 256-bit universal intrinsics (AVX2 baseline only)" ON)
  if(STEREOVIEW_SIMD256)
    set(STEREOVIEW_SIMD_DEFINITIONS CV_AVX2=1 CV_AVX=1 CV_FMA3=1 CV_SSE4_1=1 CV_SSE4_2=1 CV_SSSE3=1 CV_SSE3=1
        CV_POPCNT=1 CV_FP16=1)
  endif()
elseif(STEREOVIEW_CPU_BASELINE STREQUAL "SSE4_2")
  set(STEREOVIEW_CPU_FLAGS -msse4.2 -mpopcnt)
elseif(STEREOVIEW_CPU_BASELINE STREQUAL "NATIVE")
  set(STEREOVIEW_CPU_FLAGS -march=native)
else()
  message(FATAL_ERROR "STEREOVIEW_CPU_BASELINE must be AVX2, SSE4_2 or NATIVE, not '${STEREOVIEW_CPU_BASELINE}'")
endif()

add_compile_options(${STEREOVIEW_CPU_FLAGS})
add_compile_definitions(${STEREOVIEW_SIMD_DEFINITIONS})

if(STEREOVIEW_SANITIZE)
  # -fno-sanitize=alignment: OpenCV's universal intrinsics (inlined from its headers, e.g.
  # v_load_expand_q) load through unaligned int pointers by design, which x86 allows.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=alignment -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# --- OpenCL kernels embedded at build time (OpenCV's cl2cpp idea) -------------------------
file(GLOB STEREOVIEW_CL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/opencl/*.cl)
set(STEREOVIEW_CL_OUT ${CMAKE_BINARY_DIR}/opencl_kernels_stereoview)
add_custom_command(
  OUTPUT ${STEREOVIEW_CL_OUT}.cpp ${STEREOVIEW_CL_OUT}.hpp
  COMMAND ${CMAKE_COMMAND} "-DCL_DIR=${CMAKE_CURRENT_SOURCE_DIR}/src/opencl" "-DOUTPUT=${STEREOVIEW_CL_OUT}"
          -DMODULE=stereoview -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/cl2cpp.cmake
  DEPENDS ${STEREOVIEW_CL_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/cl2cpp.cmake
  COMMENT "Embedding OpenCL kernels (src/opencl/*.cl)")

# Dispatched files (src/*.simd.hpp; OpenCV's build compiles one variant per instruction set):
# here the one variant of STEREOVIEW_CPU_BASELINE, called through the same CV_CPU_DISPATCH line.
file(WRITE ${CMAKE_BINARY_DIR}/plane_sweep_fused.simd_declarations.hpp.tmp
  "// Generated by CMakeLists.txt (standalone build): one variant, the baseline.\n"
  "#define CV_CPU_DISPATCH_MODES_ALL BASELINE\n"
  "#ifndef CV_CPU_DISPATCH\n#define CV_CPU_DISPATCH(fn, args, modes) return (cpu_baseline::fn args)\n#endif\n")
configure_file(${CMAKE_BINARY_DIR}/plane_sweep_fused.simd_declarations.hpp.tmp
               ${CMAKE_BINARY_DIR}/plane_sweep_fused.simd_declarations.hpp COPYONLY)

# --- the library ---------------------------------------------------------------------------
file(GLOB STEREOVIEW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB_RECURSE STEREOVIEW_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/*.simd.hpp)
add_library(opencv_stereoview SHARED ${STEREOVIEW_SOURCES} ${STEREOVIEW_HEADERS}
            ${STEREOVIEW_CL_OUT}.cpp ${STEREOVIEW_CL_OUT}.hpp)
add_library(stereoview::opencv_stereoview ALIAS opencv_stereoview)
target_include_directories(opencv_stereoview
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/opencv4>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR})
target_link_libraries(opencv_stereoview PUBLIC opencv_core opencv_imgproc PRIVATE opencv_calib3d)
target_compile_options(opencv_stereoview PRIVATE -Wall -Wextra -Wno-unused-parameter)
set_target_properties(opencv_stereoview PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})

# --- install + exported CMake package -----------------------------------------------------
install(TARGETS opencv_stereoview EXPORT stereoviewTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/opencv2 DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/opencv4)
install(EXPORT stereoviewTargets NAMESPACE stereoview:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stereoview)
configure_package_config_file(cmake/stereoviewConfig.cmake.in ${CMAKE_BINARY_DIR}/stereoviewConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stereoview)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/stereoviewConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/stereoviewConfig.cmake ${CMAKE_BINARY_DIR}/stereoviewConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/stereoview)

# --- image I/O for samples, tests and benchmarks (OpenImageIO) ----------------------------
if(STEREOVIEW_BUILD_SAMPLES OR STEREOVIEW_BUILD_TESTS OR STEREOVIEW_BUILD_PERF)
  find_package(OpenImageIO CONFIG REQUIRED)
  add_library(stereoview_imageio STATIC samples/common/image_io.cpp samples/common/image_io.hpp)
  target_include_directories(stereoview_imageio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/samples/common)
  target_link_libraries(stereoview_imageio PUBLIC opencv_core opencv_imgproc OpenImageIO::OpenImageIO)
endif()

if(STEREOVIEW_BUILD_SAMPLES)
  add_subdirectory(samples)
endif()
if(STEREOVIEW_BUILD_TESTS AND BUILD_TESTING)
  add_subdirectory(test)
endif()
if(STEREOVIEW_BUILD_PERF AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/perf/CMakeLists.txt)
  add_subdirectory(perf)
endif()
if(STEREOVIEW_BUILD_FUZZERS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/test/fuzz/CMakeLists.txt)
  add_subdirectory(test/fuzz)
endif()
