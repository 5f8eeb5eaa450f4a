# Consumer tests: a tiny outside project is configured, built and run
#  (1) against the *installed* package, with find_package(aegsbfn CONFIG), and
#  (2) with add_subdirectory() on this source tree.
# Both compile the C++ example from README.md, so the README stays true.
set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/install)

add_test(NAME packaging.install
         COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_prefix})
set_tests_properties(packaging.install PROPERTIES FIXTURES_SETUP aegsbfn_installed LABELS packaging)

add_test(NAME packaging.find_package
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
                 ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DCMAKE_PREFIX_PATH=${_prefix}
                                 -DAEGSBFN_README=${PROJECT_SOURCE_DIR}/README.md
                                 -DCMAKE_BUILD_TYPE=Release
                 --test-command aegsbfn_consumer)
set_tests_properties(packaging.find_package PROPERTIES FIXTURES_REQUIRED aegsbfn_installed
                     LABELS packaging)

add_test(NAME packaging.add_subdirectory
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
                 ${CMAKE_CURRENT_SOURCE_DIR}/subdir ${CMAKE_CURRENT_BINARY_DIR}/subdir
                 --build-generator ${CMAKE_GENERATOR}
                 --build-options -DAEGSBFN_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                                 -DAEGSBFN_README=${PROJECT_SOURCE_DIR}/README.md
                                 -DCMAKE_BUILD_TYPE=Release
                 --test-command aegsbfn_subdir_consumer)
set_tests_properties(packaging.add_subdirectory PROPERTIES LABELS packaging)
