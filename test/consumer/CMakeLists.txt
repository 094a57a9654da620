# A downstream application: find_package(stereoview) and link the exported target.
cmake_minimum_required(VERSION 3.16)
project(stereoview_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(stereoview REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE stereoview::opencv_stereoview)
