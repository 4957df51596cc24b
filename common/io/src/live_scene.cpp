// The 3-D scene of a step in Foxglove's schemas: the vehicles as boxes (posed in the x–z plane for a planar run,
// by their attitudes for a 3-D one), the cable as a line strip through its nodes, the desired point and path; and
// the vehicles' frames.
#include <cmath>

#include "live_json.hpp"
#include "live_scene.hpp"
#include "tandem/core/attitude.hpp"

namespace tandem::io::live {

Vec3d scene_point(const core::Vec2& p) { return {p.x(), 0.0, p.y()}; }

Quat scene_rotation(double beta_rad) {
  // R_y(θ) turns scene z to (sin θ, 0, cos θ); the body's up axis must go to (−sin β, 0, cos β): θ = −β.
  const double half = -0.5 * beta_rad;
  return {0.0, std::sin(half), 0.0, std::cos(half)};
}

namespace detail {

Quat scene_attitude(const Eigen::Quaterniond& q_wb) { return {q_wb.x(), q_wb.y(), q_wb.z(), q_wb.w()}; }

namespace {

/// Scene points: planar (x, y) is (x, 0, y); a 3-D point is itself.
Vec3d scene_of(const core::Vec2& p) { return scene_point(p); }
Vec3d scene_of(const core::Vec3& p) { return {p.x(), p.y(), p.z()}; }

/// Where a body is drawn and how it is turned.
struct Pose {
  Vec3d p;
  Quat q;
};
Pose pose_of(const core::VehicleSample& v) { return {scene_point(v.p_m), scene_rotation(v.beta_rad)}; }
Pose pose_of(const core::VehicleSample3& v) { return {scene_of(v.p_m), scene_attitude(v.q_wb)}; }

// Drawing sizes, m: the paper gives masses and inertias, not shapes; a box this size reads well beside a 10 m cable.
constexpr double kBodyWidthM = 0.6;
constexpr double kBodyHeightM = 0.12;
constexpr double kDesiredPointM = 0.15;
constexpr double kCableThicknessM = 0.03;
constexpr double kPathThicknessM = 0.02;

struct Rgba {
  double r, g, b, a;
};
constexpr Rgba kBaseColor{0.20, 0.45, 1.00, 1.0};
constexpr Rgba kToolColor{1.00, 0.55, 0.10, 1.0};
constexpr Rgba kCableColor{0.85, 0.85, 0.85, 1.0};
constexpr Rgba kDesiredColor{0.15, 0.80, 0.30, 1.0};

void vec3(Json& j, std::string_view k, const Vec3d& v) { j.key(k).begin().field("x", v.x).field("y", v.y).field("z", v.z).end(); }
void quat(Json& j, std::string_view k, const Quat& q) {
  j.key(k).begin().field("x", q.x).field("y", q.y).field("z", q.z).field("w", q.w).end();
}
void color(Json& j, std::string_view k, const Rgba& c) {
  j.key(k).begin().field("r", c.r).field("g", c.g).field("b", c.b).field("a", c.a).end();
}
void pose(Json& j, const Vec3d& p, const Quat& q) {
  j.key("pose").begin();
  vec3(j, "position", p);
  quat(j, "orientation", q);
  j.end();
}
constexpr Quat kIdentity{0.0, 0.0, 0.0, 1.0};
constexpr Vec3d kOrigin{0.0, 0.0, 0.0};

/// A member written once by the same writer, so that inserting it gives the bytes writing it would.
template <class Write>
std::string member(Write write) {
  std::string s;
  Json j(s);
  write(j);
  return s;
}
/// The scene's constant members, formatted once: number formatting is most of what a step's JSON costs.
struct Constants {
  std::string lifetime_to_metadata = member([](Json& j) {
    j.key("lifetime").begin().field("sec", 0).field("nsec", 0).end();
    j.field("frame_locked", false);
    j.key("metadata").begin_array().end_array();
  });
  std::string body_size = member([](Json& j) { vec3(j, "size", {kBodyWidthM, kBodyWidthM, kBodyHeightM}); });
  std::string desired_size = member([](Json& j) { vec3(j, "size", {kDesiredPointM, kDesiredPointM, kDesiredPointM}); });
  std::string origin_pose = member([](Json& j) { pose(j, kOrigin, kIdentity); });
  std::string base_color = member([](Json& j) { color(j, "color", kBaseColor); });
  std::string tool_color = member([](Json& j) { color(j, "color", kToolColor); });
  std::string cable_color = member([](Json& j) { color(j, "color", kCableColor); });
  std::string desired_color = member([](Json& j) { color(j, "color", kDesiredColor); });
};
const Constants& constants() {
  static const Constants c;
  return c;
}

/// One entity with every field Foxglove's SceneEntity has; `fill(j, primitive)` writes the array of the primitive
/// kind it draws ("cubes", "spheres", "lines") and leaves the others empty.
template <class Fill>
void entity(Json& j, const char* id, const std::string& timestamp, Fill fill) {
  j.begin().member(timestamp).field("frame_id", "world").field("id", id).member(constants().lifetime_to_metadata);
  for (const char* kind : {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"}) {
    j.key(kind).begin_array();
    fill(j, std::string_view(kind));
    j.end_array();
  }
  j.end();
}

void body(Json& j, const char* id, const Pose& at, const std::string& color_member, const std::string& timestamp) {
  entity(j, id, timestamp, [&](Json& jj, std::string_view kind) {
    if (kind != "cubes") return;
    jj.begin();
    pose(jj, at.p, at.q);
    jj.member(constants().body_size).member(color_member);
    jj.end();
  });
}

template <class Points>
void line_strip(Json& j, const Points& points, double thickness_m, const std::string& color_member) {
  j.begin().field("type", 0);  // LINE_STRIP
  j.member(constants().origin_pose);
  j.field("thickness", thickness_m).field("scale_invariant", false);
  j.key("points").begin_array();
  for (const auto& p : points) {
    const Vec3d s = scene_of(p);
    j.begin().field("x", s.x).field("y", s.y).field("z", s.z).end();
  }
  j.end_array();
  j.member(color_member);
  j.key("colors").begin_array().end_array();
  j.key("indices").begin_array().end_array();
  j.end();
}

/// What a step's scene draws, each part null when it is missing. Point: core::Vec2 (planar) or core::Vec3.
template <class Point>
struct SceneParts {
  const Pose* base{nullptr};
  const Pose* tool{nullptr};
  const std::vector<Point>* cable_nodes{nullptr};
  const Point* desired{nullptr};
  const std::vector<Point>* desired_path{nullptr};
};

template <class Point>
std::string scene(const SceneParts<Point>& r, std::uint64_t t_ns) {
  std::string out;
  out.reserve(4096);
  Json j(out);
  j.begin();
  j.key("deletions").begin_array().end_array();
  j.key("entities").begin_array();
  const Constants& k = constants();
  const std::string timestamp = member([&](Json& jj) { jj.time("timestamp", t_ns); });
  if (r.base) body(j, "base", *r.base, k.base_color, timestamp);
  if (r.tool) body(j, "tool", *r.tool, k.tool_color, timestamp);
  if (r.cable_nodes) {
    entity(j, "cable", timestamp, [&](Json& jj, std::string_view kind) {
      if (kind == "lines") line_strip(jj, *r.cable_nodes, kCableThicknessM, k.cable_color);
    });
  }
  if (r.desired) {
    entity(j, "desired", timestamp, [&](Json& jj, std::string_view kind) {
      if (kind != "spheres") return;
      jj.begin();
      pose(jj, scene_of(*r.desired), kIdentity);
      jj.member(k.desired_size).member(k.desired_color);
      jj.end();
    });
  }
  if (r.desired_path) {
    entity(j, "desired_path", timestamp, [&](Json& jj, std::string_view kind) {
      if (kind == "lines") line_strip(jj, *r.desired_path, kPathThicknessM, k.desired_color);
    });
  }
  j.end_array();
  j.end();
  return out;
}

std::string frame(const Pose& at, const char* child, std::uint64_t t_ns) {
  std::string out;
  out.reserve(256);
  Json j(out);
  j.begin().time("timestamp", t_ns).field("parent_frame_id", "world").field("child_frame_id", child);
  vec3(j, "translation", at.p);
  quat(j, "rotation", at.q);
  j.end();
  return out;
}

}  // namespace

template <class D>
std::string scene_json(const Parts<D>& r, const std::vector<typename D::Vec>* desired_path, std::uint64_t t_ns) {
  const Pose base = r.base ? pose_of(*r.base) : Pose{}, tool = r.tool ? pose_of(*r.tool) : Pose{};
  return scene<typename D::Vec>({r.base ? &base : nullptr, r.tool ? &tool : nullptr,
                                 r.cable ? &r.cable->nodes_m : nullptr,
                                 r.telemetry ? &r.telemetry->p_desired_m : nullptr, desired_path},
                                t_ns);
}
template std::string scene_json(const Parts<core::Planar>&, const Path*, std::uint64_t);
template std::string scene_json(const Parts<core::Spatial>&, const Path3*, std::uint64_t);

std::string frame_json(const core::VehicleSample& v, const char* child, std::uint64_t t_ns) {
  return frame(pose_of(v), child, t_ns);
}

std::string frame_json(const core::VehicleSample3& v, const char* child, std::uint64_t t_ns) {
  return frame(pose_of(v), child, t_ns);
}

}  // namespace detail

}  // namespace tandem::io::live
