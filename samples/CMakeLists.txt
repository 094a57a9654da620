# Samples: one executable per samples/*.cpp, linked with the library and the OIIO image I/O.
file(GLOB sample_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${sample_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE opencv_stereoview stereoview_imageio opencv_calib3d)
  target_compile_definitions(${name} PRIVATE STEREOVIEW_BUNDLED_DATA="${PROJECT_SOURCE_DIR}/data")
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
