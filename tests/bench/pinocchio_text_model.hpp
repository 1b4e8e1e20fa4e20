// Rebuilds the Pinocchio model written by export_pinocchio_model.py (the PyPI `pin`
// package ships no urdfdom headers): every joint with its parent, type, axis, placement
// and inertia, then the task frames. Shared by pinocchio_side_by_side.cpp and
// casadi_peer.cpp, so both time exactly the same model.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <pinocchio/multibody.hpp>

// Returns the frame names, in the file's order; exits with 2 on a malformed file. `order`
// (if given) receives the `order` line: Pinocchio's velocity index of each generated joint.
inline std::vector<std::string> load_text_model(const char *path, pinocchio::Model &model,
                                                std::vector<int> *order = nullptr) {
  namespace pin = pinocchio;
  std::ifstream file(path);
  if (!file) { std::fprintf(stderr, "cannot read %s\n", path); std::exit(2); }
  std::string line;
  std::vector<std::string> frames;
  auto placement_of = [](std::istringstream &in) {
    Eigen::Matrix3d r;
    Eigen::Vector3d p;
    for (int i = 0; i < 9; ++i) in >> r(i / 3, i % 3);
    for (int i = 0; i < 3; ++i) in >> p[i];
    return pin::SE3(r, p);
  };
  while (std::getline(file, line)) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == "joint") {
      double parent;
      std::string kind;
      Eigen::Vector3d axis, lever;
      in >> parent >> kind >> axis[0] >> axis[1] >> axis[2];
      pin::SE3 placement = placement_of(in);
      double mass, ixx, ixy, iyy, ixz, iyz, izz;
      in >> mass >> lever[0] >> lever[1] >> lever[2] >> ixx >> ixy >> iyy >> ixz >> iyz >> izz;
      if (!in) { std::fprintf(stderr, "%s: malformed joint line\n", path); std::exit(2); }
      pin::JointIndex id;
      auto name = "j" + std::to_string(model.njoints);
      auto p = (pin::JointIndex)parent;
      if (kind == "JointModelRX") id = model.addJoint(p, pin::JointModelRX(), placement, name);
      else if (kind == "JointModelRY") id = model.addJoint(p, pin::JointModelRY(), placement, name);
      else if (kind == "JointModelRZ") id = model.addJoint(p, pin::JointModelRZ(), placement, name);
      else if (kind == "JointModelPX") id = model.addJoint(p, pin::JointModelPX(), placement, name);
      else if (kind == "JointModelPY") id = model.addJoint(p, pin::JointModelPY(), placement, name);
      else if (kind == "JointModelPZ") id = model.addJoint(p, pin::JointModelPZ(), placement, name);
      else if (kind == "JointModelRevoluteUnaligned")
        id = model.addJoint(p, pin::JointModelRevoluteUnaligned(axis), placement, name);
      else if (kind == "JointModelPrismaticUnaligned")
        id = model.addJoint(p, pin::JointModelPrismaticUnaligned(axis), placement, name);
      else { std::fprintf(stderr, "unsupported joint %s\n", kind.c_str()); std::exit(2); }
      Eigen::Matrix3d rotational;
      rotational << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
      model.appendBodyToJoint(id, pin::Inertia(mass, lever, rotational), pin::SE3::Identity());
    } else if (tag == "order" && order) {
      int index;
      while (in >> index) order->push_back(index);
    } else if (tag == "frame") {
      std::string name;
      double parent;
      in >> name >> parent;
      pin::SE3 placement = placement_of(in);
      if (!in) { std::fprintf(stderr, "%s: malformed frame line\n", path); std::exit(2); }
      model.addFrame(pin::Frame(name, (pin::JointIndex)parent, placement, pin::OP_FRAME));
      frames.push_back(name);
    }
  }
  return frames;
}
