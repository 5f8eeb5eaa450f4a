# Hardware programs: aegsbfn-servo-sim, a simulated chain of Dynamixel
# Protocol 2.0 servos on a pseudo-terminal (the device the DynamixelBus tests
# and benchmark talk to; docs/hardware.md).
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_executable(aegsbfn-servo-sim servo_sim.cpp)
target_link_libraries(aegsbfn-servo-sim PRIVATE aegsbfn::aegsbfn CLI11::CLI11 Threads::Threads
                      aegsbfn_warnings)
