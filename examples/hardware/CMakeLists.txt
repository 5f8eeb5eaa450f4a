# Hardware programs: aegsbfn-servo-sim, a simulated chain of Dynamixel
# Protocol 2.0 servos on a pseudo-terminal (the device the DynamixelBus tests
# and benchmark talk to; docs/hardware.md). With the Simbody bridge it can
# also be the stand-up plant (--plant standup).
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_executable(aegsbfn-servo-sim servo_sim.cpp)
target_link_libraries(aegsbfn-servo-sim PRIVATE aegsbfn::aegsbfn CLI11::CLI11 Threads::Threads
                      aegsbfn_warnings)
target_include_directories(aegsbfn-servo-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
if(TARGET aegsbfn::simbody AND TARGET aegsbfn_examples_common)
  target_link_libraries(aegsbfn-servo-sim PRIVATE aegsbfn_examples_common aegsbfn::simbody)
  target_compile_definitions(aegsbfn-servo-sim PRIVATE AEGSBFN_SERVO_SIM_STANDUP=1
                             AEGSBFN_MODEL_DIR="${AEGSBFN_MODEL_DIR}")
else()
  target_compile_definitions(aegsbfn-servo-sim PRIVATE AEGSBFN_SERVO_SIM_STANDUP=0)
endif()

# aegsbfn-run: a learned stand-up checkpoint through SafetyGuard + ControlLoop
# on the plant in-process, the loopback or Dynamixel servos. Needs the Simbody
# bridge (the sim target and the URDF's lumped limits) and yaml-cpp.
if(TARGET aegsbfn::simbody AND TARGET aegsbfn_examples_common)
  add_executable(aegsbfn-run run.cpp)
  target_include_directories(aegsbfn-run PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(aegsbfn-run PRIVATE aegsbfn_examples_common aegsbfn::simbody
                        Threads::Threads aegsbfn_warnings)
  target_compile_definitions(aegsbfn-run PRIVATE AEGSBFN_MODEL_DIR="${AEGSBFN_MODEL_DIR}")
endif()
