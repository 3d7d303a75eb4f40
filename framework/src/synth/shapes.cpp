// Shape builders for the synthetic classes. Coordinates: y up, the figure faces +z (bipeds,
// teddies) or +x (four-legged animals); sizes in units of about one body height.
//
// Articulated classes draw a pose and check it on a conservative capsule per body part: parts
// that are not attached to each other must stay `gap` apart, since a contact would glue a limb
// to the body a second time and add a handle (genus) the class must not have. A pose that fails
// is drawn again from the same stream, so the result is still a function of the seed.
#include "synth/shapes.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <sfx/error.hpp>

namespace sfx::synth {
namespace {

constexpr double kPi = 3.14159265358979323846;
const Vec3 kX{1, 0, 0}, kY{0, 1, 0}, kZ{0, 0, 1};

// Rodrigues' rotation of v about the unit `axis` by `angle` (right-handed).
Vec3 rotate(const Vec3& v, const Vec3& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + cross(axis, v) * s + axis * (dot(axis, v) * (1 - c));
}

// Turns direction d by `angle` toward direction `toward` (in the plane they span).
Vec3 bend(const Vec3& d, const Vec3& toward, double angle) {
  Vec3 n = cross(d, toward);
  if (norm(n) < 1e-9) n = std::abs(d.x) < 0.9 ? cross(d, kX) : cross(d, kY);
  return normalized(rotate(d, normalized(n), angle));
}

// A conservative capsule per body part; `a` is the end attached to the parent, and the first
// `trim` of the segment (the joint, inside the parent's blend) is left out of the checks.
struct Bone {
  Vec3 a, b;
  double radius;
  int parent;
  double trim;
};

class Skeleton {
 public:
  int add(const Vec3& a, const Vec3& b, double radius, int parent, double trim = 0) {
    bones_.push_back({a, b, radius, parent, trim});
    return static_cast<int>(bones_.size()) - 1;
  }
  // An ellipsoid with semi-axis `along` on unit `axis` and at most `across` elsewhere.
  int add_ellipsoid(const Vec3& center, const Vec3& axis, double along, double across, int parent) {
    // Prolate: a capsule of radius `across`; otherwise the ball of radius `across` holds it.
    const double h = std::max(along - across, 0.0);
    return add(center - axis * h, center + axis * h, across, parent);
  }
  void exempt(int i, int j) { exempt_.emplace_back(std::min(i, j), std::max(i, j)); }

  bool clear(double gap) const {
    for (std::size_t i = 0; i < bones_.size(); ++i)
      for (std::size_t j = i + 1; j < bones_.size(); ++j) {
        const Bone& p = bones_[i];
        const Bone& q = bones_[j];
        if (p.parent == static_cast<int>(j) || q.parent == static_cast<int>(i)) continue;
        if (std::find(exempt_.begin(), exempt_.end(), std::make_pair(static_cast<int>(i), static_cast<int>(j))) !=
            exempt_.end())
          continue;
        const Vec3 pa = p.a + (p.b - p.a) * p.trim, qa = q.a + (q.b - q.a) * q.trim;
        if (segment_distance(pa, p.b, qa, q.b) - p.radius - q.radius < gap) return false;
      }
    return true;
  }

 private:
  std::vector<Bone> bones_;
  std::vector<std::pair<int, int>> exempt_;
};

Frame frame_at(const Vec3& origin) {
  Frame f;
  f.origin = origin;
  return f;
}

// --- biped: a humanoid standing, walking, waving, ... --------------------------------------
void build_biped(Random& rnd, ShapeSpec& spec, Skeleton& sk) {
  Field& f = spec.field;
  spec.feature = 0.04;  // wrists
  const double thigh = rnd.uniform(0.40, 0.48), shin = rnd.uniform(0.38, 0.46);
  const double pelvis_y = thigh + shin + 0.08;
  const double torso_len = rnd.uniform(0.44, 0.56);
  const double shoulder_y = pelvis_y + torso_len;
  const double tx = rnd.uniform(0.17, 0.22), tz = rnd.uniform(0.11, 0.14);
  const double hip_x = rnd.uniform(0.11, 0.13);

  const Vec3 tc{0, pelvis_y + 0.5 * torso_len + 0.02, 0};
  const double ty = 0.5 * torso_len + 0.04;
  f.solids.push_back(ellipsoid(frame_at(tc), {tx, ty, tz}, 0));
  const int torso = sk.add_ellipsoid(tc, kY, ty, std::max(tx, tz), -1);

  const Vec3 pc{0, pelvis_y, 0};
  const double px = hip_x + 0.07, py = 0.11, pz = tz + 0.01;
  f.solids.push_back(ellipsoid(frame_at(pc), {px, py, pz}, 0.06));
  const int pelvis = sk.add_ellipsoid(pc, kX, px, std::max(py, pz), torso);

  const double neck_len = rnd.uniform(0.07, 0.11), neck_r = rnd.uniform(0.048, 0.058);
  const Vec3 neck_a{0, shoulder_y - 0.04, 0}, neck_b{0, shoulder_y + neck_len, 0};
  f.solids.push_back(capsule(neck_a, neck_b, neck_r, neck_r * 0.9, 0.05));
  const int neck = sk.add(neck_a, neck_b, neck_r, torso);

  const double hx = rnd.uniform(0.09, 0.11), hy = rnd.uniform(0.11, 0.13), hz = rnd.uniform(0.10, 0.12);
  // (Draws in separate statements: the order of evaluating function arguments is unspecified.)
  const double nod = rnd.degrees(-20, 20), tilt = rnd.degrees(-15, 15);
  const Vec3 head_up = rotate(rotate(kY, kX, nod), kZ, tilt);
  const Vec3 hc = neck_b + head_up * (0.85 * hy) + Vec3{0, 0, 0.01};
  f.solids.push_back(ellipsoid(Frame::oriented(hc, head_up, kX), {hx, hz, hy}, 0.04));
  const int head = sk.add_ellipsoid(hc, head_up, hy, std::max(hx, hz), neck);
  sk.exempt(head, torso);  // the chin may rest on the chest: one junction with the neck, no loop

  for (double side : {1.0, -1.0}) {
    // Arm: abduction from hanging, forward swing, elbow bent forward.
    const Vec3 shoulder{side * (tx + 0.01), shoulder_y - 0.06, 0};
    const double upper = rnd.uniform(0.27, 0.33), fore = rnd.uniform(0.24, 0.30);
    const double abduction = rnd.degrees(20, 110), swing = rnd.degrees(-40, 70);
    const Vec3 d = rotate(rotate(-1.0 * kY, kZ, side * abduction), kX, -swing);
    const Vec3 elbow = shoulder + d * upper;
    const Vec3 d2 = bend(d, kZ, rnd.degrees(0, 100));
    const Vec3 wrist = elbow + d2 * fore;
    const Vec3 hand = wrist + d2 * 0.05;
    f.solids.push_back(capsule(shoulder, elbow, 0.05, 0.042, 0.04));
    f.solids.push_back(capsule(elbow, wrist, 0.042, 0.034, 0.03));
    f.solids.push_back(sphere(hand, 0.048, 0.03));
    const int b_upper = sk.add(shoulder, elbow, 0.05, torso, 0.35);
    const int b_fore = sk.add(elbow, wrist, 0.042, b_upper);
    sk.add(hand, hand, 0.048, b_fore);

    // Leg: abduction, hip flexion, knee bent backward, foot forward.
    const Vec3 hip{side * hip_x, pelvis_y - 0.04, 0};
    const double flex = rnd.degrees(-30, 55);
    const double spread = rnd.degrees(5, 14);
    const Vec3 e = rotate(rotate(-1.0 * kY, kZ, side * spread), kX, -flex);
    const Vec3 knee = hip + e * thigh;
    const double knee_max = std::min(90.0, flex * 180 / kPi + 50);
    const Vec3 e2 = bend(e, -1.0 * kZ, rnd.degrees(0, std::max(5.0, knee_max)));
    const Vec3 ankle = knee + e2 * shin;
    const Vec3 toe_dir = normalized(rotate(Vec3{0, -0.15, 1}, kY, side * rnd.degrees(0, 20)));
    const Vec3 toe = ankle + toe_dir * rnd.uniform(0.13, 0.17);
    f.solids.push_back(capsule(hip, knee, 0.075, 0.056, 0.05));
    f.solids.push_back(capsule(knee, ankle, 0.056, 0.042, 0.03));
    f.solids.push_back(capsule(ankle, toe, 0.046, 0.038, 0.03));
    const int b_thigh = sk.add(hip, knee, 0.075, pelvis, 0.3);
    const int b_shin = sk.add(knee, ankle, 0.056, b_thigh);
    sk.add(ankle, toe, 0.046, b_shin);
  }
}

// --- fourleg: body, chest, neck and head, four legs, tail ----------------------------------
void build_fourleg(Random& rnd, ShapeSpec& spec, Skeleton& sk) {
  Field& f = spec.field;
  spec.feature = 0.035;  // tail tip
  const double len = rnd.uniform(0.9, 1.4);
  const double ry = rnd.uniform(0.15, 0.22), rz = ry * rnd.uniform(0.8, 1.0);
  const double leg = rnd.uniform(0.6, 0.9), thigh = leg * rnd.uniform(0.45, 0.55), shin = leg - thigh;
  const double body_y = leg + 0.5 * ry;
  const double s = ry / 0.2;  // limb thickness follows the body

  const Vec3 bc{0, body_y, 0};
  f.solids.push_back(ellipsoid(frame_at(bc), {0.5 * len, ry, rz}, 0));
  const int body = sk.add_ellipsoid(bc, kX, 0.5 * len, std::max(ry, rz), -1);
  const double chest_r = ry * rnd.uniform(1.0, 1.2);
  const Vec3 chest_c{0.5 * len - 1.1 * chest_r, body_y + 0.1 * ry, 0};
  f.solids.push_back(sphere(chest_c, chest_r, 0.08));
  const int chest = sk.add(chest_c, chest_c, chest_r, body);

  for (double fb : {1.0, -1.0})
    for (double side : {1.0, -1.0}) {
      const Vec3 top{fb * (0.5 * len - 0.9 * ry), body_y - 0.3 * ry, side * (0.5 * rz + 0.05)};
      const double spread = rnd.degrees(4, 10), swing = rnd.degrees(-25, 25);
      const Vec3 d = rotate(rotate(-1.0 * kY, kX, -side * spread), kZ, swing);
      const Vec3 knee = top + d * thigh;
      const Vec3 d2 = bend(d, fb > 0 ? -1.0 * kX : kX, rnd.degrees(0, 35));
      const Vec3 foot = knee + d2 * shin;
      const Vec3 toe = foot + Vec3{0.07, -0.01, 0};
      f.solids.push_back(capsule(top, knee, 0.075 * s, 0.058 * s, 0.05));
      f.solids.push_back(capsule(knee, foot, 0.055 * s, 0.045 * s, 0.03));
      f.solids.push_back(capsule(foot, toe, 0.05 * s, 0.045 * s, 0.03));
      const int b_thigh = sk.add(top, knee, 0.075 * s, body, 0.3);
      if (fb > 0) sk.exempt(b_thigh, chest);
      const int b_shin = sk.add(knee, foot, 0.055 * s, b_thigh);
      sk.add(foot, toe, 0.05 * s, b_shin);
    }

  const double nu = rnd.degrees(15, 70), neck_len = rnd.uniform(0.25, 0.5);
  const Vec3 neck_a{0.5 * len - 0.08, body_y + 0.3 * ry, 0};
  const Vec3 nd{std::cos(nu), std::sin(nu), 0};
  const Vec3 neck_b = neck_a + nd * neck_len;
  f.solids.push_back(capsule(neck_a, neck_b, 0.5 * ry, 0.38 * ry, 0.06));
  const int neck = sk.add(neck_a, neck_b, 0.5 * ry, body, 0.3);
  sk.exempt(neck, chest);

  const double pitch = nu - rnd.degrees(40, 100), head_half = rnd.uniform(0.13, 0.2);
  const Vec3 hd{std::cos(pitch), std::sin(pitch), 0};
  const Vec3 hc = neck_b + hd * (0.6 * head_half);
  const double head_r = std::max(0.075, 0.45 * ry);
  f.solids.push_back(ellipsoid(Frame::oriented(hc, hd, kY), {head_r, 0.9 * head_r, head_half}, 0.05));
  sk.add_ellipsoid(hc, hd, head_half, head_r, neck);

  const double tau = rnd.degrees(-45, 50), t1 = rnd.uniform(0.18, 0.32), t2 = rnd.uniform(0.12, 0.25);
  const Vec3 tail_a{-0.5 * len + 0.06, body_y + 0.2 * ry, 0};
  const Vec3 td1{-std::cos(tau), std::sin(tau), 0};
  const Vec3 tail_m = tail_a + td1 * t1;
  const Vec3 td2 = normalized(rotate(td1, kZ, rnd.degrees(-35, 35)));
  const Vec3 tail_b = tail_m + td2 * t2;
  f.solids.push_back(capsule(tail_a, tail_m, 0.045, 0.04, 0.04));
  f.solids.push_back(capsule(tail_m, tail_b, 0.04, 0.034, 0.02));
  const int tail = sk.add(tail_a, tail_m, 0.045, body, 0.3);
  sk.add(tail_m, tail_b, 0.04, tail);
}

// --- teddy: big head with ears and snout, round body, fat short limbs ----------------------
// Each limb is one capsule leaving the convex body, so it can only meet the body at its root.
void build_teddy(Random& rnd, ShapeSpec& spec, Skeleton& sk) {
  Field& f = spec.field;
  spec.feature = 0.08;  // ears
  const double bx = rnd.uniform(0.36, 0.46), by = rnd.uniform(0.45, 0.58), bz = rnd.uniform(0.32, 0.40);
  f.solids.push_back(ellipsoid(frame_at({0, 0, 0}), {bx, by, bz}, 0));
  const int body = sk.add_ellipsoid({0, 0, 0}, kY, by, std::max(bx, bz), -1);

  const double hr = rnd.uniform(0.28, 0.38);
  const Vec3 hc{0, by + 0.5 * hr, rnd.uniform(0.0, 0.06)};
  f.solids.push_back(sphere(hc, hr, 0.1));
  const int head = sk.add(hc, hc, hr, body);
  const double ear_r = rnd.uniform(0.08, 0.12), ear_a = rnd.degrees(35, 50);
  for (double side : {1.0, -1.0}) {
    const Vec3 ec = hc + Vec3{side * std::sin(ear_a), std::cos(ear_a), -0.1} * (0.95 * hr);
    f.solids.push_back(sphere(ec, ear_r, 0.04));
    sk.add(ec, ec, ear_r, head);
  }
  const double sn = hr / 0.33;
  const Vec3 snout = hc + Vec3{0, -0.15 * hr, 0.85 * hr};
  f.solids.push_back(ellipsoid(frame_at(snout), Vec3{0.12, 0.09, 0.1} * sn, 0.05));
  sk.add(snout, snout, 0.12 * sn, head);

  for (double side : {1.0, -1.0}) {
    const Vec3 shoulder{side * 0.75 * bx, 0.45 * by, 0.02};
    const double abduction = rnd.degrees(35, 110), swing = rnd.degrees(-20, 60);
    const Vec3 d = rotate(rotate(-1.0 * kY, kZ, side * abduction), kX, -swing);
    const double arm_len = rnd.uniform(0.28, 0.4), arm_r = rnd.uniform(0.12, 0.15);
    const Vec3 hand = shoulder + d * (0.7 * bx + arm_len);
    f.solids.push_back(capsule(shoulder, hand, arm_r, 0.9 * arm_r, 0.08));
    sk.add(shoulder, hand, arm_r, body, 0.45);

    const double leg_r = rnd.uniform(0.15, 0.19);
    const Vec3 hip{side * std::max(0.55 * bx, leg_r + 0.07), -0.55 * by, 0.05};
    const double spread = rnd.degrees(8, 20), flex = rnd.degrees(0, 90);
    const Vec3 e = rotate(rotate(-1.0 * kY, kZ, side * spread), kX, -flex);
    const Vec3 foot = hip + e * (0.45 * by + rnd.uniform(0.25, 0.38));
    f.solids.push_back(capsule(hip, foot, leg_r, 1.05 * leg_r, 0.08));
    sk.add(hip, foot, 1.05 * leg_r, body, 0.45);
  }
}

// --- cup: a round-edged cylinder hollowed from the top, with a handle ----------------------
void build_cup(Random& rnd, ShapeSpec& spec) {
  Field& f = spec.field;
  const double radius = rnd.uniform(0.35, 0.5), height = rnd.uniform(0.65, 1.15);
  const double wall = rnd.uniform(0.09, 0.12), base = rnd.uniform(0.08, 0.12);
  f.solids.push_back(
      rounded_cylinder(Frame::oriented({0, 0.5 * height, 0}, kY), radius, 0.5 * height, rnd.uniform(0.03, 0.06), 0));
  // Some cups have a thick rounded lip or a foot ring (both merged into the wall: no new handle).
  if (rnd.coin(0.4)) {
    Frame lip = Frame::oriented({0, height - 0.5 * wall, 0}, kY);
    f.solids.push_back(torus(lip, radius - 0.5 * wall, radius - 0.5 * wall, 0.6 * wall, kPi, 0.03));
  }
  if (rnd.coin(0.4)) {
    Frame foot = Frame::oriented({0, 0.04, 0}, kY);
    f.solids.push_back(torus(foot, radius - 0.02, radius - 0.02, 0.05, kPi, 0.04));
  }
  // Cavity: from the base up through the rim (its top end is far above the cup).
  const double cav_lo = base, cav_hi = height + 0.5;
  f.cuts.push_back(rounded_cylinder(Frame::oriented({0, 0.5 * (cav_lo + cav_hi), 0}, kY), radius - wall,
                                    0.5 * (cav_hi - cav_lo), 0.06, 0.03));
  // Handle: an arc of an (elliptic) torus in the xy plane centred outside the wall, its ends sunk
  // to mid-wall. The hole it leaves is at least offset + ring_u - tube wide.
  const double tube = rnd.uniform(0.045, 0.065);
  const double offset = rnd.uniform(0.05, 0.12);
  const double ring_v = rnd.uniform(0.17, std::min(0.3, 0.5 * height - tube - 0.06));
  const double ring_u = std::max(ring_v * rnd.uniform(0.7, 1.1), offset + 0.5 * wall + 0.03);
  const double yc = rnd.uniform(ring_v + tube + 0.05, height - ring_v - tube - 0.05);
  Frame hf;
  hf.origin = {radius + offset, yc, 0};
  const double arc = std::acos(std::max(-1.0, (-offset - 0.5 * wall) / ring_u));
  f.solids.push_back(torus(hf, ring_u, ring_v, tube, arc, 0.04));
  spec.feature = std::min(tube, 0.5 * wall);
}

// --- glasses: two rims joined by a bridge, two temples with ear bends ----------------------
void build_glasses(Random& rnd, ShapeSpec& spec) {
  Field& f = spec.field;
  const double ru = rnd.uniform(0.3, 0.42), rv = ru * rnd.uniform(0.65, 1.0);
  const double tube = rnd.uniform(0.038, 0.05), bridge = rnd.uniform(0.12, 0.26);
  const double temple_len = rnd.uniform(1.0, 1.4), temple_r = rnd.uniform(0.032, 0.04);
  const double cx = 0.5 * bridge + ru;
  spec.feature = std::min(tube, temple_r);
  for (double side : {1.0, -1.0}) {
    Frame rim;
    rim.origin = {side * cx, 0, 0};
    f.solids.push_back(torus(rim, ru, rv, tube, kPi, 0.03));
  }
  // Bridge: an arch between the inner sides of the rims, slightly above their centres.
  const double by = 0.3 * rv;
  const double bx = 0.5 * bridge + ru * (1 - std::sqrt(std::max(0.0, 1 - (by / rv) * (by / rv))));
  const double arch = rnd.uniform(0.0, 0.08);
  f.solids.push_back(capsule({-bx - 0.02, by, 0}, {0, by + arch, 0}, tube, tube, 0.02));
  f.solids.push_back(capsule({0, by + arch, 0}, {bx + 0.02, by, 0}, tube, tube, 0.02));
  // Temples: from the outer top of each rim backwards, opened or folded a little, then bent down.
  const double hinge_y = 0.35 * rv;
  const double hinge_x = cx + ru * std::sqrt(1 - 0.35 * 0.35);
  const double drop = rnd.degrees(20, 45), ear_len = rnd.uniform(0.18, 0.3);
  for (double side : {1.0, -1.0}) {
    const Vec3 hinge{side * (hinge_x + 0.01), hinge_y, -0.01};
    const Vec3 end_piece = hinge + Vec3{side * 0.06, 0, -0.04};
    const Vec3 d = normalized(rotate(Vec3{0, 0, -1}, kY, -side * rnd.degrees(-6, 12)));
    const Vec3 ear = end_piece + d * temple_len;
    const Vec3 d2 = bend(d, -1.0 * kY, drop);
    const Vec3 tip = ear + d2 * ear_len;
    f.solids.push_back(capsule(hinge, end_piece, 1.1 * temple_r, temple_r, 0.02));
    f.solids.push_back(capsule(end_piece, ear, temple_r, temple_r, 0.02));
    f.solids.push_back(capsule(ear, tip, temple_r, 0.9 * temple_r, 0.02));
  }
}

// --- part: CAD-like parts with two through holes --------------------------------------------
void build_part(Random& rnd, ShapeSpec& spec) {
  Field& f = spec.field;
  const std::uint64_t variant = rnd.below(3);
  if (variant == 0) {
    // A plate with two holes.
    spec.variant = "plate";
    const double hx = rnd.uniform(0.7, 1.0), hz = rnd.uniform(0.35, 0.55), hy = rnd.uniform(0.08, 0.12);
    const double round = rnd.uniform(0.035, 0.05);
    f.solids.push_back(rounded_box(frame_at({0, 0, 0}), {hx, hy, hz}, round, 0));
    const double hole = rnd.uniform(0.1, std::min(0.18, hz - 0.15));
    const double x = hx - hole - rnd.uniform(0.12, 0.25);
    spec.feature = std::min(hole, hy);
    // An optional boss between the holes gives the plates some variety.
    const double boss = std::min(0.2, x - hole - 0.14);
    if (boss >= 0.1 && rnd.coin())
      f.solids.push_back(rounded_cylinder(Frame::oriented({0, hy, 0}, kY), boss, rnd.uniform(0.1, 0.2), 0.03, 0.04));
    for (double side : {1.0, -1.0})
      f.cuts.push_back(rounded_cylinder(Frame::oriented({side * x, 0, 0}, kY), hole, hy + 0.6, 0.0, 0.03));
  } else if (variant == 1) {
    // An L-bracket: a base and an upright plate, one hole in each.
    spec.variant = "bracket";
    const double w = rnd.uniform(0.35, 0.5), t = rnd.uniform(0.09, 0.13);
    const double base_len = rnd.uniform(0.6, 0.9), up_len = rnd.uniform(0.6, 0.9);
    const double round = 0.035;
    f.solids.push_back(rounded_box(frame_at({0.5 * base_len, 0, 0}), {0.5 * base_len + t, t, w}, round, 0));
    f.solids.push_back(rounded_box(frame_at({0, 0.5 * up_len, 0}), {t, 0.5 * up_len + t, w}, round, 0.08));
    const double hole = rnd.uniform(0.1, std::min(0.17, w - 0.15));
    spec.feature = std::min(hole, t);
    f.cuts.push_back(
        rounded_cylinder(Frame::oriented({0.5 * (t + base_len) + 0.05, 0, 0}, kY), hole, t + 0.3, 0, 0.03));
    f.cuts.push_back(rounded_cylinder(Frame::oriented({0, 0.5 * (t + up_len) + 0.05, 0}, kX), hole, t + 0.3, 0, 0.03));
  } else {
    // A flanged cylinder: a boss on a round flange with two bolt holes.
    spec.variant = "flange";
    const double rc = rnd.uniform(0.2, 0.32), hc = rnd.uniform(0.3, 0.5);
    const double rf = rc + rnd.uniform(0.36, 0.46), tf = rnd.uniform(0.08, 0.12);
    f.solids.push_back(rounded_cylinder(Frame::oriented({0, 0, 0}, kY), rf, tf, 0.04, 0));
    f.solids.push_back(rounded_cylinder(Frame::oriented({0, tf + hc, 0}, kY), rc, hc, 0.04, 0.06));
    const double hole = rnd.uniform(0.06, 0.09);
    spec.feature = std::min(hole, tf);
    const double ring = 0.5 * (rc + rf);
    const double phi = rnd.degrees(0, 180);
    for (double side : {1.0, -1.0})
      f.cuts.push_back(rounded_cylinder(
          Frame::oriented({side * ring * std::cos(phi), 0, side * ring * std::sin(phi)}, kY), hole, tf + 0.3, 0, 0.03));
  }
}

template <class Build>
ShapeSpec posed(const char* name, Random& rnd, double gap, Build build) {
  constexpr int kAttempts = 500;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    ShapeSpec spec;
    Skeleton sk;
    build(rnd, spec, sk);
    if (sk.clear(gap)) return spec;
  }
  throw Error(std::string("synth: no ") + name + " pose without self-contact found in " + std::to_string(kAttempts) +
              " draws; this is a bug in the shape generator");
}

struct ClassInfo {
  const char* name;
  std::size_t genus;
};
// The genus each class is built to have (the builders' geometry must agree).
constexpr ClassInfo kClasses[] = {{"biped", 0}, {"fourleg", 0}, {"cup", 1}, {"glasses", 2}, {"teddy", 0}, {"part", 2}};

}  // namespace

const std::vector<std::string>& class_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const ClassInfo& c : kClasses) v.push_back(c.name);
    return v;
  }();
  return names;
}

std::size_t class_genus(const std::string& class_name) {
  for (const ClassInfo& c : kClasses)
    if (class_name == c.name) return c.genus;
  std::string known;
  for (const ClassInfo& c : kClasses) known += std::string(known.empty() ? "" : ", ") + c.name;
  throw ConfigError("synth: unknown shape class '" + class_name + "'; the classes are " + known);
}

ShapeSpec build_shape(const std::string& class_name, Random& rnd) {
  const std::size_t genus = class_genus(class_name);  // throws for unknown classes
  ShapeSpec spec;
  if (class_name == "biped")
    spec = posed("biped", rnd, 0.07, build_biped);
  else if (class_name == "fourleg")
    spec = posed("fourleg", rnd, 0.07, build_fourleg);
  else if (class_name == "teddy")
    spec = posed("teddy", rnd, 0.08, build_teddy);
  else if (class_name == "cup")
    build_cup(rnd, spec);
  else if (class_name == "glasses")
    build_glasses(rnd, spec);
  else
    build_part(rnd, spec);
  spec.genus = genus;
  return spec;
}

}  // namespace sfx::synth
