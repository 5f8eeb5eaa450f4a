// aegsbfn/simbody/urdf_reader.hpp - reads the subset of URDF that the
// project's robot models use into an Eigen-only aegsbfn::RobotModel.
//
// It implements no paper equation; it turns models/hoap1/hoap1.urdf (the
// simulated HOAP-1 of Kanoh & Itoh 2007) into the hand-off type of
// aegsbfn/kinematics/robot_model.hpp. The XML is parsed with SimTK::Xml, so
// the reader adds no dependency beyond Simbody.
//
// Supported (docs/model.md, "The URDF subset"):
//  * <robot name>, with <link> and <joint> children; other top-level elements
//    (<material>, <transmission>, <gazebo>, ...) are ignored;
//  * <link name> with at most one <inertial> (<origin>, <mass value>,
//    <inertia ixx ixy ixz iyy iyz izz>) and any number of <collision>
//    elements whose <geometry> is a <sphere radius> or a <box size>;
//    <visual> is ignored;
//  * <joint name type> of type "revolute" (with <axis xyz>, default 1 0 0,
//    normalised on reading, and <limit lower upper effort velocity>;
//    lower/upper default to 0, effort and velocity are required) or "fixed";
//    <origin xyz rpy> defaults to identity; <dynamics>, <calibration> and
//    <safety_controller> are ignored.
// Not supported, reported as errors: joint types continuous, prismatic,
// floating and planar; <mimic>; collision geometry other than sphere/box.
//
// Rules checked before a model is returned (a file either yields a complete,
// consistent model or throws, never a partial one):
//  * names present, non-empty and unique among links and among joints;
//  * every number parses completely ("1.2.3", "1e", "" fail) and is finite;
//  * mass > 0; inertia positive definite and its principal moments satisfy
//    the triangle inequality (Ia + Ib >= Ic), as any rigid body's must;
//  * a link without <inertial> is a massless frame: it must be attached to
//    its parent by a fixed joint and must not be the parent of a revolute
//    joint (the root always needs an inertial);
//  * every joint's parent and child name a link; no link is the child of two
//    joints; exactly one root link; no cycles; revolute axis non-zero;
//    lower <= upper; effort and velocity >= 0; sphere radius and box sizes > 0.
// Every problem found is reported in one std::runtime_error whose message
// starts with the source name (the file path) and names each offending
// element, e.g. "hoap1.urdf: link 'r_foot_link': mass must be finite and > 0,
// got -0.3". Before SimTK::Xml sees the text, checkXmlWellFormed
// (xml_well_formed.hpp) rejects XML syntax errors the same way, with the
// line and column.
//
// Thread safety: the functions are reentrant; they share no state.
#pragma once

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "aegsbfn/core/error.hpp"
#include "aegsbfn/kinematics/robot_model.hpp"
#include "aegsbfn/simbody/simbody.hpp"
#include "aegsbfn/simbody/xml_well_formed.hpp"

namespace aegsbfn {

namespace urdf_detail {

/// One problem found in one element; collected, then thrown together.
struct ElementError {
  std::string message;
};

/// A number as written in messages: up to 10 significant digits, so that
/// -0.3 reads "-0.3" (concat prints 17).
inline std::string num(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

template <class... Parts>
[[noreturn]] void fail(Parts&&... parts) {
  throw ElementError{concat(std::forward<Parts>(parts)...)};
}

/// Parses a whitespace-separated list of exactly `count` finite numbers,
/// the value of attribute `name` of <tag>. The label is joined only for a
/// message, so reading a valid file builds none.
inline std::vector<double> parseNumbers(std::string_view text, std::size_t count,
                                        std::string_view name, std::string_view tag) {
  const auto what = [&] { return concat("attribute '", name, "' of <", tag, ">"); };
  std::vector<double> out;
  std::size_t at = 0;
  while (at < text.size()) {
    while (at < text.size() && std::isspace(static_cast<unsigned char>(text[at]))) ++at;
    if (at == text.size()) break;
    std::size_t end = at;
    while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end]))) ++end;
    std::string_view token = text.substr(at, end - at);
    std::string_view digits = token;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    double value = 0.0;
    const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size())
      fail(what(), ": '", token, "' is not a number");
    if (!std::isfinite(value)) fail(what(), ": '", token, "' is not a finite number");
    out.push_back(value);
    at = end;
  }
  if (out.size() != count)
    fail(what(), ": expected ", count, count == 1 ? " number" : " numbers", ", got ", out.size(),
         " in '", text, "'");
  return out;
}

inline std::string attribute(SimTK::Xml::Element& elt, const char* name) {
  if (!elt.hasAttribute(name))
    fail("<", elt.getElementTag(), "> is missing the required attribute '", name, "'");
  return elt.getRequiredAttributeValue(name);
}

inline double numberAttribute(SimTK::Xml::Element& elt, const char* name) {
  return parseNumbers(attribute(elt, name), 1, name, elt.getElementTag())[0];
}

inline double optionalNumberAttribute(SimTK::Xml::Element& elt, const char* name, double def) {
  return elt.hasAttribute(name) ? numberAttribute(elt, name) : def;
}

inline Eigen::Vector3d vectorAttribute(SimTK::Xml::Element& elt, const char* name,
                                       const Eigen::Vector3d& def) {
  if (!elt.hasAttribute(name)) return def;
  const std::vector<double> v =
      parseNumbers(elt.getRequiredAttributeValue(name), 3, name, elt.getElementTag());
  return {v[0], v[1], v[2]};
}

/// The only child element with this tag, an invalid element if there is
/// none; more than one is an error.
inline SimTK::Xml::Element optionalChild(SimTK::Xml::Element& parent, const char* tag) {
  SimTK::Array_<SimTK::Xml::Element> all = parent.getAllElements(tag);
  if (all.size() > 1)
    fail("<", parent.getElementTag(), "> has ", all.size(), " <", tag,
         "> elements, expected at most one");
  return all.empty() ? SimTK::Xml::Element() : all[0];
}

inline SimTK::Xml::Element requiredChild(SimTK::Xml::Element& parent, const char* tag) {
  SimTK::Xml::Element child = optionalChild(parent, tag);
  if (!child.isValid()) fail("<", parent.getElementTag(), "> is missing the required <", tag, ">");
  return child;
}

inline Pose parseOrigin(SimTK::Xml::Element& parent) {
  Pose pose;
  SimTK::Xml::Element origin = optionalChild(parent, "origin");
  if (origin.isValid()) {
    pose.xyz = vectorAttribute(origin, "xyz", Eigen::Vector3d::Zero());
    pose.rpy = vectorAttribute(origin, "rpy", Eigen::Vector3d::Zero());
  }
  return pose;
}

inline Inertial parseInertial(SimTK::Xml::Element& elt) {
  Inertial in;
  in.origin = parseOrigin(elt);
  SimTK::Xml::Element mass = requiredChild(elt, "mass");
  in.mass = numberAttribute(mass, "value");
  if (!(in.mass > 0.0)) fail("mass must be finite and > 0, got ", num(in.mass));
  SimTK::Xml::Element inertia = requiredChild(elt, "inertia");
  const double ixx = numberAttribute(inertia, "ixx"), ixy = numberAttribute(inertia, "ixy"),
               ixz = numberAttribute(inertia, "ixz"), iyy = numberAttribute(inertia, "iyy"),
               iyz = numberAttribute(inertia, "iyz"), izz = numberAttribute(inertia, "izz");
  in.inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(in.inertia, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d p = eig.eigenvalues();  // ascending
  if (!(p(0) > 0.0))
    fail("inertia (ixx ", num(ixx), ", iyy ", num(iyy), ", izz ", num(izz), ", ixy ", num(ixy),
         ", ixz ", num(ixz), ", iyz ", num(iyz),
         ") is not positive definite: smallest principal moment ", num(p(0)));
  if (p(0) + p(1) < p(2) * (1.0 - 1e-9))
    fail("inertia violates the triangle inequality: principal moments ", num(p(0)), ", ", num(p(1)),
         ", ", num(p(2)), " (the two smaller must add up to at least the largest)");
  return in;
}

inline CollisionShape parseCollision(SimTK::Xml::Element& elt) {
  CollisionShape shape;
  shape.name = elt.getOptionalAttributeValue("name", "");
  const std::string label =
      shape.name.empty() ? std::string("<collision>") : concat("<collision> '", shape.name, "'");
  try {
    shape.origin = parseOrigin(elt);
    SimTK::Xml::Element geometry = requiredChild(elt, "geometry");
    SimTK::Array_<SimTK::Xml::Element> kinds = geometry.getAllElements();
    if (kinds.size() != 1)
      fail("<geometry> must hold exactly one shape element, it holds ", kinds.size());
    SimTK::Xml::Element kind = kinds[0];
    const std::string tag = kind.getElementTag();
    if (tag == "sphere") {
      shape.type = CollisionShape::Type::Sphere;
      shape.radius = numberAttribute(kind, "radius");
      if (!(shape.radius > 0.0)) fail("sphere radius must be > 0, got ", num(shape.radius));
    } else if (tag == "box") {
      shape.type = CollisionShape::Type::Box;
      if (!kind.hasAttribute("size")) fail("<box> is missing the required attribute 'size'");
      shape.size = vectorAttribute(kind, "size", Eigen::Vector3d::Zero());
      if (!(shape.size.minCoeff() > 0.0))
        fail("box sizes must be > 0, got ", num(shape.size.x()), " ", num(shape.size.y()), " ",
             num(shape.size.z()));
    } else {
      fail("collision geometry <", tag, "> is not supported (only <sphere> and <box>)");
    }
  } catch (const ElementError& e) {
    fail(label, ": ", e.message);
  }
  return shape;
}

inline Link parseLink(SimTK::Xml::Element& elt) {
  Link link;
  link.name = attribute(elt, "name");
  if (link.name.empty()) fail("attribute 'name' is empty");
  SimTK::Xml::Element inertial = optionalChild(elt, "inertial");
  if (inertial.isValid()) link.inertial = parseInertial(inertial);
  for (SimTK::Xml::Element collision : elt.getAllElements("collision"))
    link.collisions.push_back(parseCollision(collision));
  return link;
}

inline Joint parseJoint(SimTK::Xml::Element& elt) {
  Joint joint;
  joint.name = attribute(elt, "name");
  if (joint.name.empty()) fail("attribute 'name' is empty");
  const std::string type = attribute(elt, "type");
  if (type == "revolute") {
    joint.type = Joint::Type::Revolute;
  } else if (type == "fixed") {
    joint.type = Joint::Type::Fixed;
  } else if (type == "continuous" || type == "prismatic" || type == "floating" ||
             type == "planar") {
    fail("joint type '", type, "' is not supported (this reader handles 'revolute' and 'fixed')");
  } else {
    fail("unknown joint type '", type,
         "' (URDF types are revolute, continuous, prismatic, fixed, floating, planar)");
  }
  SimTK::Xml::Element parent = requiredChild(elt, "parent");
  joint.parent = attribute(parent, "link");
  SimTK::Xml::Element child = requiredChild(elt, "child");
  joint.child = attribute(child, "link");
  if (joint.parent.empty() || joint.child.empty())
    fail("parent and child link names must not be empty");
  joint.origin = parseOrigin(elt);
  if (optionalChild(elt, "mimic").isValid()) fail("<mimic> is not supported");
  if (joint.type == Joint::Type::Revolute) {
    SimTK::Xml::Element axis = optionalChild(elt, "axis");
    if (axis.isValid()) {
      if (!axis.hasAttribute("xyz")) fail("<axis> is missing the required attribute 'xyz'");
      joint.axis = vectorAttribute(axis, "xyz", Eigen::Vector3d::UnitX());
    }
    const double norm = joint.axis.norm();
    if (!(norm > 1e-12))
      fail("axis must be non-zero, got ", num(joint.axis.x()), " ", num(joint.axis.y()), " ",
           num(joint.axis.z()));
    joint.axis /= norm;
    SimTK::Xml::Element limit = optionalChild(elt, "limit");
    if (!limit.isValid()) fail("a revolute joint needs a <limit> element");
    joint.limits.lower = optionalNumberAttribute(limit, "lower", 0.0);
    joint.limits.upper = optionalNumberAttribute(limit, "upper", 0.0);
    joint.limits.effort = numberAttribute(limit, "effort");
    joint.limits.velocity = numberAttribute(limit, "velocity");
    if (joint.limits.lower > joint.limits.upper)
      fail("limit lower ", num(joint.limits.lower), " > upper ", num(joint.limits.upper));
    if (joint.limits.effort < 0.0)
      fail("limit effort must be >= 0, got ", num(joint.limits.effort));
    if (joint.limits.velocity < 0.0)
      fail("limit velocity must be >= 0, got ", num(joint.limits.velocity));
  }
  return joint;
}

/// The label an element gets in messages before its name is known.
inline std::string elementLabel(SimTK::Xml::Element& elt, std::size_t index) {
  const std::string tag = elt.getElementTag();
  if (elt.hasAttribute("name") && !elt.getRequiredAttributeValue("name").empty())
    return concat(tag, " '", elt.getRequiredAttributeValue("name"), "'");
  return concat(tag, " #", index + 1, " (unnamed)");
}

/// Tree rules across links and joints; appends one message per problem.
inline void checkTree(const RobotModel& model, std::vector<std::string>& problems) {
  std::map<std::string, std::size_t, std::less<>> linkIndex;
  for (std::size_t i = 0; i < model.links.size(); ++i)
    if (!linkIndex.emplace(model.links[i].name, i).second)
      problems.push_back(concat("link '", model.links[i].name, "': duplicate link name"));
  std::set<std::string, std::less<>> jointNames;
  for (const Joint& j : model.joints)
    if (!jointNames.insert(j.name).second)
      problems.push_back(concat("joint '", j.name, "': duplicate joint name"));

  std::map<std::string, const Joint*, std::less<>> parentOf;
  bool dangling = false;
  for (const Joint& j : model.joints) {
    if (linkIndex.find(j.parent) == linkIndex.end()) {
      problems.push_back(
          concat("joint '", j.name, "': parent link '", j.parent, "' does not exist"));
      dangling = true;
    }
    if (linkIndex.find(j.child) == linkIndex.end()) {
      problems.push_back(concat("joint '", j.name, "': child link '", j.child, "' does not exist"));
      dangling = true;
    }
    if (j.parent == j.child)
      problems.push_back(
          concat("joint '", j.name, "': link '", j.child, "' is its own parent (a cycle)"));
    const auto [it, inserted] = parentOf.emplace(j.child, &j);
    if (!inserted)
      problems.push_back(concat("link '", j.child, "': child of two joints, '", it->second->name,
                                "' and '", j.name, "'"));
  }
  if (dangling || !problems.empty()) return;

  std::vector<std::string> roots;
  for (const Link& l : model.links)
    if (parentOf.find(l.name) == parentOf.end()) roots.push_back(l.name);
  if (roots.size() > 1) {
    std::string list;
    for (const auto& r : roots) list += (list.empty() ? "'" : ", '") + r + "'";
    problems.push_back(concat("robot '", model.name, "': more than one root link (", list,
                              "); every link but one must be the child of a joint"));
  }
  // With at most one parent per link, a link from which the parent chain never
  // reaches a root lies on a cycle.
  bool cycleFound = false;
  for (const Link& l : model.links) {
    if (cycleFound) break;
    std::set<std::string_view> seen;
    std::string_view at = l.name;
    std::vector<std::string_view> chain;
    while (true) {
      const auto it = parentOf.find(at);
      if (it == parentOf.end()) break;
      if (!seen.insert(at).second) {
        std::string list;
        for (auto n : chain) list += concat(list.empty() ? "'" : " -> '", n, "'");
        problems.push_back(concat("link '", l.name, "': the joints form a cycle (", list, ")"));
        cycleFound = true;
        break;
      }
      chain.push_back(it->second->name);
      at = it->second->parent;
    }
  }
  if (roots.empty() && problems.empty())
    problems.push_back(concat("robot '", model.name, "': no root link (the joints form a cycle)"));
  if (!problems.empty()) return;

  for (const Link& l : model.links) {
    if (l.inertial) continue;
    const auto it = parentOf.find(l.name);
    if (it == parentOf.end()) {
      problems.push_back(
          concat("link '", l.name, "': missing <inertial>; the root link needs mass"));
      continue;
    }
    if (it->second->type != Joint::Type::Fixed)
      problems.push_back(concat("link '", l.name,
                                "': missing <inertial>; only a link attached by a "
                                "fixed joint may be a massless frame, but joint '",
                                it->second->name, "' is revolute"));
    for (const Joint& j : model.joints)
      if (j.parent == l.name && j.type == Joint::Type::Revolute)
        problems.push_back(concat("link '", l.name,
                                  "': missing <inertial>, but it is the parent of "
                                  "revolute joint '",
                                  j.name, "'"));
  }
}

}  // namespace urdf_detail

/// Parses URDF text into a RobotModel.
/// @param xmlText    the URDF document
/// @param sourceName the name used in error messages (a file path, or e.g. "<string>")
/// @throws std::runtime_error naming the source, each offending element and the problem
[[nodiscard]] inline RobotModel parseUrdf(std::string_view xmlText, std::string_view sourceName) {
  using namespace urdf_detail;
  // SimTK::Xml is TinyXML built with assertions, which can abort on damaged
  // text; it is given only text that checkXmlWellFormed accepts, NUL-padded
  // (TinyXML reads a few bytes ahead at some points).
  checkXmlWellFormed(xmlText, sourceName);
  std::string padded(xmlText);
  padded.append(16, '\0');
  SimTK::Xml::Document doc;
  try {
    doc.readFromString(padded.c_str());
  } catch (const std::exception& e) {
    throw std::runtime_error(concat(sourceName, ": not well-formed XML (SimTK::Xml): ", e.what()));
  }
  SimTK::Xml::Element root = doc.getRootElement();
  if (root.getElementTag() != "robot")
    throw std::runtime_error(
        concat(sourceName, ": the root element is <", root.getElementTag(), ">, expected <robot>"));

  RobotModel model;
  std::vector<std::string> problems;
  try {
    model.name = attribute(root, "name");
  } catch (const ElementError& e) {
    problems.push_back(concat("robot: ", e.message));
  }
  std::size_t index = 0;
  for (SimTK::Xml::Element elt : root.getAllElements()) {
    const std::string tag = elt.getElementTag();
    if (tag != "link" && tag != "joint") continue;
    try {
      if (tag == "link")
        model.links.push_back(parseLink(elt));
      else
        model.joints.push_back(parseJoint(elt));
    } catch (const ElementError& e) {
      problems.push_back(concat(elementLabel(elt, index), ": ", e.message));
    } catch (const std::exception& e) {
      problems.push_back(concat(elementLabel(elt, index), ": ", e.what()));
    }
    ++index;
  }
  if (problems.empty() && model.links.empty()) problems.push_back("robot: no <link> elements");
  if (problems.empty()) checkTree(model, problems);
  if (!problems.empty()) {
    std::string message = concat(sourceName, ": ");
    for (std::size_t i = 0; i < problems.size(); ++i) message += (i ? "; " : "") + problems[i];
    throw std::runtime_error(message);
  }
  return model;
}

/// Reads a URDF file into a RobotModel (see parseUrdf for the rules).
/// @param path file path; it appears in every error message
/// @throws std::runtime_error if the file cannot be read or is invalid
[[nodiscard]] inline RobotModel readUrdf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(concat(path, ": cannot open the URDF file for reading"));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(concat(path, ": error while reading the URDF file"));
  return parseUrdf(text.str(), path);
}

}  // namespace aegsbfn
