# Example programs. Each area is added when its folder exists.
foreach(area demo classic tools standup stamping hardware)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
