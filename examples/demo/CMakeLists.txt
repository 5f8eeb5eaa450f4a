add_executable(aegsbfn-demo growth_demo.cpp)
target_link_libraries(aegsbfn-demo PRIVATE aegsbfn::aegsbfn aegsbfn_warnings)
