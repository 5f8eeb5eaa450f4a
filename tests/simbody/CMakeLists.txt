# Tests of the Simbody bridge (aegsbfn::simbody). Built only when Simbody was
# found. To add your own tests, append one aegsbfn_add_test() line per file
# group below; keep this file a plain list.
if(NOT TARGET aegsbfn::simbody)
  return()
endif()

aegsbfn_add_test(test_urdf SOURCES test_urdf_reader.cpp test_urdf_hoap1.cpp
                 test_xml_well_formed.cpp
                 LIBS aegsbfn::simbody LABELS unit simbody)
# parseUrdf against urdfdom (liburdfdom-dev), test only: docs/model.md.
find_package(urdfdom CONFIG QUIET)
if(urdfdom_FOUND)
  aegsbfn_add_test(test_urdf_urdfdom SOURCES test_urdf_urdfdom.cpp
                   LIBS aegsbfn::simbody urdfdom::urdfdom_model LABELS unit simbody)
endif()
aegsbfn_add_test(test_plant SOURCES test_plant_humanoid.cpp test_plant_sagittal.cpp
                 LIBS aegsbfn::simbody LABELS unit simbody)
