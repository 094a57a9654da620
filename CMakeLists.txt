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
# The dispatched files (src/<name>.simd.hpp): the hot loops of the stages in universal
# intrinsics, compiled for the baseline and for AVX2 and AVX-512, chosen at run time.
set(STEREOVIEW_DISPATCHED_FILES cpu_path matching_cost disparity_selection plane_sweep_fused
    aggregation_square aggregation_shiftable aggregation_boundary aggregation_truncated
    aggregation_adaptive aggregation_semiglobal inverse_warping hole_handling disparity_first_warping)
if(COMMAND ocv_define_module)
  set(the_description "Real-time stereo-based view synthesis")
  # OpenCV compiles each for its baseline and for the variants of its CPU_DISPATCH among these,
  # and CV_CPU_DISPATCH picks one at run time; no CPU flags are set here.
  foreach(f ${STEREOVIEW_DISPATCHED_FILES})
    ocv_add_dispatched_file(${f} AVX2 AVX512_SKX)
  endforeach()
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
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64|i[3-6]86)$")
  set(_stereoview_x86 ON)
else()
  set(_stereoview_x86 OFF)
endif()
if(_stereoview_x86)
  set(STEREOVIEW_CPU_BASELINE "SSE4_2" CACHE STRING "Instruction set every CPU of the build must have: SSE4_2 or AVX2")
  set(STEREOVIEW_CPU_DISPATCH "AVX2;AVX512_SKX" CACHE STRING "Variants of the dispatched files, chosen at run time: AVX2, AVX512_SKX (empty: none)")
else()
  set(STEREOVIEW_CPU_BASELINE "DEFAULT" CACHE STRING "Instruction set every CPU of the build must have: DEFAULT (the compiler's, NEON on AArch64)")
  set(STEREOVIEW_CPU_DISPATCH "" CACHE STRING "Variants of the dispatched files (none outside x86)")
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d)

# CPU paths, OpenCV's way (its cmake/OpenCVCompilerOptimizations.cmake): every file is
# compiled for the baseline, and the dispatched files (src/*.simd.hpp) once more for each
# variant of STEREOVIEW_CPU_DISPATCH, in a namespace of its own (opt_AVX2, ...); CV_CPU_DISPATCH
# picks the best variant the CPU has at run time (cv::checkHardwareSupport, so OpenCV's
# OPENCV_CPU_DISABLE and cv::setUseOptimized(false) force a lower one).
# Outside OpenCV's build its headers set only CV_SSE2/CV_NEON from the compiler's macros
# (cv_cpu_dispatch.h's compatibility branch); the CV_<feature> macros below select the
# universal intrinsics' backend of each variant (intrin.hpp): 128-bit SSE4.2, 256-bit AVX2,
# 512-bit AVX-512.
set(_sv_flags_SSE4_2 -msse4.2 -mpopcnt)
set(_sv_defs_SSE4_2 CV_SSE3=1 CV_SSSE3=1 CV_SSE4_1=1 CV_SSE4_2=1 CV_POPCNT=1)
set(_sv_flags_AVX2 ${_sv_flags_SSE4_2} -mavx -mavx2 -mfma -mf16c)
set(_sv_defs_AVX2 ${_sv_defs_SSE4_2} CV_AVX=1 CV_AVX2=1 CV_FMA3=1 CV_FP16=1)
set(_sv_flags_AVX512_SKX ${_sv_flags_AVX2} -mavx512f -mavx512cd -mavx512vl -mavx512bw -mavx512dq
    -Wno-maybe-uninitialized) # GCC 12: false positives inside avx512fintrin.h
set(_sv_defs_AVX512_SKX ${_sv_defs_AVX2} CV_AVX_512F=1 CV_AVX512_COMMON=1 CV_AVX512_SKX=1 CV_AVX_512CD=1
    CV_AVX_512VL=1 CV_AVX_512BW=1 CV_AVX_512DQ=1)
# CV_CPU_COMPILE_<f> / CV_CPU_DISPATCH_COMPILE_<f>: what cv_cpu_helper.h reads to expand CV_CPU_DISPATCH
set(_sv_impl_SSE4_2 SSE SSE2 SSE3 SSSE3 SSE4_1 POPCNT SSE4_2)
set(_sv_impl_AVX2 ${_sv_impl_SSE4_2} AVX FP16 AVX2 FMA3)
set(_sv_impl_AVX512_SKX ${_sv_impl_AVX2} AVX_512F AVX512_COMMON AVX512_SKX)
if(STEREOVIEW_CPU_BASELINE STREQUAL "SSE4_2" OR STEREOVIEW_CPU_BASELINE STREQUAL "AVX2")
  set(STEREOVIEW_CPU_FLAGS ${_sv_flags_${STEREOVIEW_CPU_BASELINE}})
  set(STEREOVIEW_SIMD_DEFINITIONS ${_sv_defs_${STEREOVIEW_CPU_BASELINE}})
  foreach(f ${_sv_impl_${STEREOVIEW_CPU_BASELINE}})
    list(APPEND STEREOVIEW_SIMD_DEFINITIONS CV_CPU_COMPILE_${f}=1)
  endforeach()
elseif(STEREOVIEW_CPU_BASELINE STREQUAL "DEFAULT")
  set(STEREOVIEW_CPU_FLAGS "")
  set(STEREOVIEW_SIMD_DEFINITIONS "")
else()
  message(FATAL_ERROR "STEREOVIEW_CPU_BASELINE must be SSE4_2, AVX2 (x86) or DEFAULT, not '${STEREOVIEW_CPU_BASELINE}'")
endif()
set(STEREOVIEW_DISPATCH_MODES "")
foreach(m ${STEREOVIEW_CPU_DISPATCH})
  if(NOT DEFINED _sv_flags_${m} OR NOT _stereoview_x86)
    message(FATAL_ERROR "STEREOVIEW_CPU_DISPATCH: unknown variant '${m}' (AVX2, AVX512_SKX on x86)")
  endif()
  list(FIND _sv_impl_${STEREOVIEW_CPU_BASELINE} ${m} _in_baseline)
  if(_in_baseline EQUAL -1) # a variant the baseline already holds adds nothing
    list(APPEND STEREOVIEW_DISPATCH_MODES ${m})
    list(APPEND STEREOVIEW_SIMD_DEFINITIONS CV_CPU_DISPATCH_COMPILE_${m}=1)
  endif()
endforeach()
message(STATUS "stereoview: CPU baseline ${STEREOVIEW_CPU_BASELINE}, dispatched variants: ${STEREOVIEW_DISPATCH_MODES}")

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

# Dispatched files: src/<name>.simd.hpp, compiled for the baseline inside the file that calls it
# and here once per variant (<name>.<mode>.cpp), with <name>.simd_declarations.hpp declaring the
# variants and CV_CPU_DISPATCH_MODES_ALL, as ocv_add_dispatched_file() does in OpenCV's tree.
set(STEREOVIEW_DISPATCH_SOURCES "")
function(stereoview_add_dispatched_file name)
  set(simd ${CMAKE_CURRENT_SOURCE_DIR}/src/${name}.simd.hpp)
  set(decl "// Generated by CMakeLists.txt (stereoview_add_dispatched_file): the variants of ${name}.simd.hpp.\n")
  set(modes "")
  foreach(m ${STEREOVIEW_DISPATCH_MODES})
    string(TOLOWER ${m} ml)
    set(cpp ${CMAKE_BINARY_DIR}/dispatch/${name}.${ml}.cpp)
    file(WRITE ${cpp}.tmp "// Generated by CMakeLists.txt: ${name}.simd.hpp compiled for ${m}.\n"
         "#include \"precomp.hpp\"\n#include \"${simd}\"\n")
    configure_file(${cpp}.tmp ${cpp} COPYONLY)
    set(defs CV_CPU_DISPATCH_MODE=${m})
    foreach(f ${_sv_impl_${m}})
      list(APPEND defs CV_CPU_COMPILE_${f}=1)
    endforeach()
    set_source_files_properties(${cpp} PROPERTIES COMPILE_OPTIONS "${_sv_flags_${m}}"
                                COMPILE_DEFINITIONS "${defs};${_sv_defs_${m}}")
    list(APPEND STEREOVIEW_DISPATCH_SOURCES ${cpp})
    string(APPEND decl "#define CV_CPU_DISPATCH_MODE ${m}\n#include \"cpu_include_simd_declarations.hpp\"\n")
    list(INSERT modes 0 ${m})
  endforeach()
  list(APPEND modes BASELINE)
  string(REPLACE ";" ", " modes "${modes}")
  set(decl "#define CV_CPU_SIMD_FILENAME \"${simd}\"\n${decl}#define CV_CPU_DISPATCH_MODES_ALL ${modes}\n#undef CV_CPU_SIMD_FILENAME\n")
  file(WRITE ${CMAKE_BINARY_DIR}/dispatch/${name}.simd_declarations.hpp.tmp "${decl}")
  configure_file(${CMAKE_BINARY_DIR}/dispatch/${name}.simd_declarations.hpp.tmp
                 ${CMAKE_BINARY_DIR}/dispatch/${name}.simd_declarations.hpp COPYONLY)
  set(STEREOVIEW_DISPATCH_SOURCES ${STEREOVIEW_DISPATCH_SOURCES} PARENT_SCOPE)
endfunction()
foreach(f ${STEREOVIEW_DISPATCHED_FILES})
  stereoview_add_dispatched_file(${f})
endforeach()

# --- the library ---------------------------------------------------------------------------
file(GLOB STEREOVIEW_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
file(GLOB_RECURSE STEREOVIEW_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp
     ${CMAKE_CURRENT_SOURCE_DIR}/src/*.simd.hpp)
# The variants come last: an inline function that a variant object emits out of line (std::vector
# growth, say) is compiled with that variant's instructions, and the linker keeps the first copy
# it meets, the baseline's. The generated declarations (dispatch/) come before the build folder
# in the include path, ahead of any stale copy an older layout left there.
add_library(opencv_stereoview SHARED ${STEREOVIEW_SOURCES} ${STEREOVIEW_HEADERS}
            ${STEREOVIEW_CL_OUT}.cpp ${STEREOVIEW_CL_OUT}.hpp ${STEREOVIEW_DISPATCH_SOURCES})
add_library(stereoview::opencv_stereoview ALIAS opencv_stereoview)
target_include_directories(opencv_stereoview
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/opencv4>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_BINARY_DIR}/dispatch ${CMAKE_BINARY_DIR})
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
