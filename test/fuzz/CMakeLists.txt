# libFuzzer targets (clang only): configured by the top-level CMakeLists with
# -DSTEREOVIEW_BUILD_FUZZERS=ON. scripts/fuzz.sh configures, builds and runs them.
#
# libFuzzer needs the code under test instrumented for coverage (-fsanitize=fuzzer-no-link)
# and, to turn memory errors and undefined behaviour into findings, ASan + UBSan in the
# library as well as in the fuzzer. With -DSTEREOVIEW_SANITIZE=ON the top-level file already
# adds ASan + UBSan to every target; otherwise they are added to the library here.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STEREOVIEW_BUILD_FUZZERS needs clang (libFuzzer): configure with "
                      "CC=clang CXX=clang++ in a fresh build directory (see scripts/fuzz.sh)")
endif()

# -fno-sanitize=alignment as in the top-level STEREOVIEW_SANITIZE: OpenCV's universal intrinsics
# load through unaligned int pointers by design.
set(STEREOVIEW_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize=alignment -fno-sanitize-recover=all
    -fno-omit-frame-pointer)
target_compile_options(opencv_stereoview PRIVATE -fsanitize=fuzzer-no-link -g)
if(NOT STEREOVIEW_SANITIZE)
  target_compile_options(opencv_stereoview PRIVATE ${STEREOVIEW_FUZZ_SANITIZERS})
  target_link_options(opencv_stereoview PRIVATE -fsanitize=address,undefined)
endif()

add_executable(fuzz_synthesize fuzz_synthesize.cpp)
target_link_libraries(fuzz_synthesize PRIVATE opencv_stereoview)
target_compile_options(fuzz_synthesize PRIVATE -g ${STEREOVIEW_FUZZ_SANITIZERS} -fsanitize=fuzzer)
target_link_options(fuzz_synthesize PRIVATE -fsanitize=fuzzer,address,undefined)
