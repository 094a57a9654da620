# opencv_perf_stereoview: Google Benchmark (OpenCV's ts/perf framework is not shipped by Debian);
# the same benchmark bodies run on OpenCV's perf framework in OpenCV's tree (perf_precomp.hpp).
# Run:  build/bin/opencv_perf_stereoview --benchmark_format=json > perf.json
#       python3 scripts/perf_report.py --input perf.json   (writes doc/performance.md)
find_package(benchmark REQUIRED)
add_executable(opencv_perf_stereoview perf_main.cpp perf_scenes.cpp perf_pipeline.cpp perf_stages.cpp perf_growth.cpp
               perf_disparity_first.cpp perf_common.hpp perf_precomp.hpp)
target_include_directories(opencv_perf_stereoview PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/test ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(opencv_perf_stereoview PRIVATE opencv_stereoview stereoview_imageio opencv_calib3d benchmark::benchmark)
# Middlebury scenes: $STEREOVIEW_DATA at run time, else ../shared/data/middlebury beside the
# checkout; Teddy falls back to the copy bundled in data/teddy.
target_compile_definitions(opencv_perf_stereoview PRIVATE
  STEREOVIEW_DEFAULT_DATA="${PROJECT_SOURCE_DIR}/../shared/data/middlebury"
  STEREOVIEW_BUNDLED_DATA="${PROJECT_SOURCE_DIR}/data")
# The UMat (OpenCL) benchmarks: the CPU names with /ocl appended. They need an OpenCL device:
# on a CPU-only machine run with OPENCV_OPENCL_DEVICE=:CPU: (PoCL).
file(GLOB STEREOVIEW_PERF_OCL CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/opencl/*.cpp)
target_sources(opencv_perf_stereoview PRIVATE ${STEREOVIEW_PERF_OCL})
