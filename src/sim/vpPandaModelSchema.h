// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpPandaModelSchema.h
  \brief Internal, header-only (not installed): the schema of the robot data file
  (data/panda.yaml), one entry per key with its type, range, unit and doc, read by
  vpPandaModel::load through the project's schema machinery (src/common/vpYamlSchema.h) and
  printed in the README's simulator section and the fuzz dictionary by the case-study tools.

  The ranges are those of a 7-DOF arm of the Panda's class, wide enough for any such arm and
  narrow enough to refuse what no motor or link is (the Panda's own values in brackets):
  DH lengths |a|, |d| <= 2 m [<= 0.384], angles within one turn; joint positions within one turn
  [2.90, 3.75 rad]; joint speeds in (0, 10] rad/s [2.175-2.61]; accelerations in (0, 100] rad/s^2
  [7.5-20]; torques in [1, 1000] Nm [12-87: a wrist below 1 Nm could not hold its own link];
  Cartesian speeds in (0, 10] m/s, rad/s [1.7, 2.5]; link masses in [0.01, 50] kg [0.65-4.97];
  centres of mass within 1 m of the link frame; inertia entries |I| <= 10 kg m^2 [<= 0.71]
  (positive definite and physically feasible, checked by vpPandaModel); 1 to 64 collision
  capsules of radius (0, 0.5] m and length [0, 2] m (an empty list would turn collision
  detection off).
*/
#pragma once

#include <cmath>
#include <string>

#include <visp_proximity/sim/vpPandaModel.h>

#include "../common/vpYamlSchema.h"

namespace vpPandaModelSchema
{
using vpYamlSchema::Kind;
using vpYamlSchema::Value;
using vpYamlSchema::Where;
using PE = vpYamlSchema::Entry<vpPandaModelData>;
using PandaSchema = vpYamlSchema::Schema<vpPandaModelData>;

constexpr double kTurn = 6.283185307179586;  // 2 pi

inline PE num(std::string path, vpYamlSchema::Range r, std::string unit, std::string doc,
              std::function<double &(vpPandaModelData &, const Where &)> ref)
{
  return vpYamlSchema::numberEntry<vpPandaModelData>(std::move(path), r, std::move(unit), std::move(doc), ref);
}
inline PE nums(std::string path, std::size_t n, vpYamlSchema::Range r, std::string unit, std::string doc,
               std::function<double *(vpPandaModelData &, const Where &)> ref)
{
  return vpYamlSchema::numbersEntry<vpPandaModelData>(std::move(path), n, r, std::move(unit), std::move(doc), ref);
}
inline PE listOf(std::string path, long long lo, long long hi, std::string doc,
                 std::function<void(vpPandaModelData &, std::size_t)> resize = nullptr)
{
  PE e = PE::make(std::move(path), Kind::list);
  e.lo = lo;
  e.hi = hi;
  e.doc = std::move(doc);
  if (resize)
    e.set = [resize](vpPandaModelData &d, const Value &v, const Where &) { resize(d, v.size); };
  return e;
}
inline PE mapOf(std::string path, std::string doc)
{
  return vpYamlSchema::mapEntry<vpPandaModelData>(std::move(path), std::move(doc));
}

inline void addDH(PandaSchema &s, const std::string &p, std::function<vpPandaDH &(vpPandaModelData &, const Where &)> dh)
{
  s.add(num(p + ".a", vpYamlSchema::closed(-2.0, 2.0), "m", "DH length a (along x of the previous frame)",
            [dh](vpPandaModelData &d, const Where &w) -> double & { return dh(d, w).a; }));
  s.add(num(p + ".d", vpYamlSchema::closed(-2.0, 2.0), "m", "DH offset d (along z)",
            [dh](vpPandaModelData &d, const Where &w) -> double & { return dh(d, w).d; }));
  s.add(num(p + ".alpha", vpYamlSchema::closed(-kTurn, kTurn), "rad", "DH twist alpha (about x)",
            [dh](vpPandaModelData &d, const Where &w) -> double & { return dh(d, w).alpha; }));
}

inline PandaSchema makeSchema()
{
  using vpYamlSchema::closed;
  using vpYamlSchema::openClosed;
  PandaSchema s;
  s.fileDoc = "data/panda.yaml";
  {
    PE e = PE::make("name", Kind::text);
    e.maxLen = 64;
    e.doc = "robot name";
    e.optional("panda");
    e.set = [](vpPandaModelData &d, const Value &v, const Where &) { d.name = v.s; };
    s.add(e);
  }
  s.add(listOf("dh", 7, 7, "joints {a, d, alpha}, modified (Craig) DH: Rx(alpha) Tx(a) Rz(q) Tz(d)"));
  addDH(s, "dh[]", [](vpPandaModelData &d, const Where &w) -> vpPandaDH & { return d.dh.at(w.index(0)); });
  s.add(mapOf("flange", "fixed transform joint 7 -> flange"));
  addDH(s, "flange", [](vpPandaModelData &d, const Where &) -> vpPandaDH & { return d.flange; });
  s.add(mapOf("limits", "joint and Cartesian limits"));
  s.add(nums("limits.q_min", 7, closed(-kTurn, kTurn), "rad", "lower joint limits (< q_max)",
             [](vpPandaModelData &d, const Where &) { return d.qMin.data(); }));
  s.add(nums("limits.q_max", 7, closed(-kTurn, kTurn), "rad", "upper joint limits",
             [](vpPandaModelData &d, const Where &) { return d.qMax.data(); }));
  s.add(nums("limits.qdot_max", 7, openClosed(0.0, 10.0), "rad/s", "joint speed limits",
             [](vpPandaModelData &d, const Where &) { return d.qdotMax.data(); }));
  s.add(nums("limits.tau_max", 7, closed(1.0, 1000.0), "Nm", "joint torque limits",
             [](vpPandaModelData &d, const Where &) { return d.tauMax.data(); }));
  s.add(nums("limits.qddot_max", 7, openClosed(0.0, 100.0), "rad/s^2", "joint acceleration limits",
             [](vpPandaModelData &d, const Where &) { return d.qddotMax.data(); }));
  s.add(num("limits.v_max", openClosed(0.0, 10.0), "m/s", "Cartesian translation speed limit",
            [](vpPandaModelData &d, const Where &) -> double & { return d.vMax; }));
  s.add(num("limits.w_max", openClosed(0.0, 10.0), "rad/s", "Cartesian rotation speed limit",
            [](vpPandaModelData &d, const Where &) -> double & { return d.wMax; }));
  s.add(listOf("links", 7, 7, "link inertias {mass, com, inertia}"));
  s.add(num("links[].mass", closed(0.01, 50.0), "kg", "link mass",
            [](vpPandaModelData &d, const Where &w) -> double & { return d.links.at(w.index(0)).mass; }));
  s.add(nums("links[].com", 3, closed(-1.0, 1.0), "m", "centre of mass in the DH link frame",
             [](vpPandaModelData &d, const Where &w) { return d.links.at(w.index(0)).com.data(); }));
  s.add(nums("links[].inertia", 6, closed(-10.0, 10.0), "kg m^2",
             "tensor about the COM, link-frame axes: Ixx Iyy Izz Ixy Ixz Iyz (positive definite, feasible)",
             [](vpPandaModelData &d, const Where &w) { return d.links.at(w.index(0)).inertia.data(); }));
  s.add(listOf("capsules", 1, 64, "collision capsules {link, center, axis, radius, length, frame_rz}",
               [](vpPandaModelData &d, std::size_t n) { d.capsules.assign(n, vpPandaCapsule{}); }));
  {
    PE e = PE::make("capsules[].link", Kind::integer);
    e.lo = 0;
    e.hi = 7;
    e.doc = "0 = base, 1..7 = links";
    e.set = [](vpPandaModelData &d, const Value &v, const Where &w) { d.capsules.at(w.index(0)).link = static_cast<int>(v.i); };
    s.add(e);
  }
  s.add(nums("capsules[].center", 3, closed(-1.0, 1.0), "m", "segment centre in the (turned) link frame",
             [](vpPandaModelData &d, const Where &w) { return d.capsules.at(w.index(0)).center.data(); }));
  {
    PE e = PE::make("capsules[].axis", Kind::choice);
    e.values = {"x", "y", "z"};
    e.doc = "segment axis in the (turned) link frame";
    e.set = [](vpPandaModelData &d, const Value &v, const Where &w) {
      auto &axis = d.capsules.at(w.index(0)).axis;
      axis = {0.0, 0.0, 0.0};
      axis[static_cast<std::size_t>(v.s[0] - 'x')] = 1.0;
    };
    s.add(e);
  }
  s.add(num("capsules[].radius", openClosed(0.0, 0.5), "m", "capsule radius",
            [](vpPandaModelData &d, const Where &w) -> double & { return d.capsules.at(w.index(0)).radius; }));
  s.add(num("capsules[].length", closed(0.0, 2.0), "m", "distance between the sphere centres",
            [](vpPandaModelData &d, const Where &w) -> double & { return d.capsules.at(w.index(0)).length; }));
  {
    PE e = PE::make("capsules[].frame_rz", Kind::number);
    e.range = closed(-kTurn, kTurn);
    e.unit = "rad";
    e.doc = "center and axis are given in the link frame turned by frame_rz about its z axis";
    e.optional("0");
    e.set = [](vpPandaModelData &d, const Value &v, const Where &w) {
      // Centre and axis are given in the link frame turned by rz about its z axis: map to the link frame.
      vpPandaCapsule &cap = d.capsules.at(w.index(0));
      const double cr = std::cos(v.x), sr = std::sin(v.x);
      const auto c = cap.center, a = cap.axis;
      cap.center = {cr * c[0] - sr * c[1], sr * c[0] + cr * c[1], c[2]};
      cap.axis = {cr * a[0] - sr * a[1], sr * a[0] + cr * a[1], a[2]};
    };
    s.add(e);
  }
  return s;
}

/*! The schema of data/panda.yaml (built once). */
inline const PandaSchema &schema()
{
  static const PandaSchema s = makeSchema();
  return s;
}
}  // namespace vpPandaModelSchema
