#include "mmeloc/event_driver/sim_camera.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

#include "mmeloc/event_driver/sim_geometry.hpp"
#include "mmeloc/event_driver/sim_rain.hpp"
#include "sim_random.hpp"

namespace mmeloc::event_driver::sim {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kPi = std::numbers::pi;

// One thing covering one pixel during part of a step: [t0, t1) [us from the step start], the log
// intensity it shows, its distance along the ray (nearest wins) and the ramp durations of its
// entering and leaving edges (0 = a step).
struct Record {
  float t0, t1;
  float level;  // ln(I + dark)
  float depth;  // ray parameter: Z in the camera frame
  float rise_in, rise_out;
  float tau_us;  // photoreceptor time constant while it is shown
  float sigma;   // shot noise of a stretch showing it
  std::uint32_t label;
  std::uint32_t pix;  // the pixel covered
};

// What a layer shows: computed once per layer and step.
struct Look {
  float level, tau_us, sigma;
};

// A drone-attached plane at one instant, in E: origin c, in-plane axes e1 (x_D), e2 (y_D),
// normal n (z_D) and n . c. Pixel ray m = (x_n, y_n, 1) meets it at s m, s = d / (n . m); its
// plane coordinates are (s (e1 . m) - e1 . c, s (e2 . m) - e2 . c).
struct Frame {
  Eigen::Vector3f c, e1, e2, n;
  float d, c1, c2;
};

Frame make_frame(const Eigen::Vector3d& c_E, const Eigen::Matrix3d& R_ED) {
  Frame f;
  f.c = c_E.cast<float>();
  f.e1 = R_ED.col(0).cast<float>();
  f.e2 = R_ED.col(1).cast<float>();
  f.n = R_ED.col(2).cast<float>();
  f.d = f.n.dot(f.c);
  f.c1 = f.e1.dot(f.c);
  f.c2 = f.e2.dot(f.c);
  return f;
}

// Plane coordinates (u, v) and ray parameter s of ray (mx, my, 1); false if behind the camera.
inline bool plane_coords(const Frame& f, float mx, float my, float& u, float& v, float& s) {
  const float den = f.n.x() * mx + f.n.y() * my + f.n.z();
  if (den == 0.0f) return false;
  s = f.d / den;
  if (!(s > 0.0f)) return false;
  u = s * (f.e1.x() * mx + f.e1.y() * my + f.e1.z()) - f.c1;
  v = s * (f.e2.x() * mx + f.e2.y() * my + f.e2.z()) - f.c2;
  return true;
}

// Signed distances [m] in a plane: negative inside.
inline float sd_box(float u, float v, float hx, float hy) {
  const float qx = std::fabs(u) - hx, qy = std::fabs(v) - hy;
  const float ox = std::max(qx, 0.0f), oy = std::max(qy, 0.0f);
  return std::sqrt(ox * ox + oy * oy) + std::min(std::max(qx, qy), 0.0f);
}
inline float sd_capsule(float u, float v, float ax, float ay, float bx, float by, float r) {
  const float px = u - ax, py = v - ay, dx = bx - ax, dy = by - ay;
  const float dd = dx * dx + dy * dy;
  const float h = dd > 0.0f ? std::clamp((px * dx + py * dy) / dd, 0.0f, 1.0f) : 0.0f;
  const float ex = px - h * dx, ey = py - h * dy;
  return std::sqrt(ex * ex + ey * ey) - r;
}
inline float sd_circle(float u, float v, float cx, float cy, float r) {
  const float dx = u - cx, dy = v - cy;
  return std::sqrt(dx * dx + dy * dy) - r;
}

// A 2-D silhouette as a union of primitives (box centred at the origin, capsules, circles).
struct Shape {
  enum Kind : std::uint8_t { kBox, kCapsule, kCircle } kind;
  float a, b, c, d, r;  // box: a, b half sizes; capsule: (a, b) -> (c, d), r; circle: (a, b), r
  float sd(float u, float v) const {
    switch (kind) {
      case kBox:
        return sd_box(u, v, a, b);
      case kCapsule:
        return sd_capsule(u, v, a, b, c, d, r);
      case kCircle:
        return sd_circle(u, v, a, b, r);
    }
    return 1e9f;
  }
};

inline float wrap_pi(float a) {
  constexpr float kPiF = static_cast<float>(kPi), kTwoPiF = static_cast<float>(kTwoPi);
  if (a > kPiF) a -= kTwoPiF;
  if (a <= -kPiF) a += kTwoPiF;
  return a;
}

// Fraction of [x1, x2] covered by bands of width w centred on the multiples of `cell`.
double band_coverage(double x1, double x2, double cell, double w) {
  if (x2 <= x1) return 0.0;
  // F(y): covered length in [0, y) with bands shifted to start at multiples of the cell.
  auto F = [&](double y) {
    const double k = std::floor(y / cell);
    return k * w + std::min(y - k * cell, w);
  };
  return std::clamp((F(x2 + 0.5 * w) - F(x1 + 0.5 * w)) / (x2 - x1), 0.0, 1.0);
}

// Ray-box (yawed about z) intersection distance, or +inf.
double ray_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const scenario::Box& box) {
  const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
  auto to_local = [&](const Eigen::Vector3d& v) {
    return Eigen::Vector3d(c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z());
  };
  const Eigen::Vector3d ol = to_local(o - box.center_W), dl = to_local(d);
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double h = 0.5 * box.size_m[i];
    if (std::abs(dl[i]) < 1e-15) {
      if (std::abs(ol[i]) > h) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (-h - ol[i]) / dl[i], tb = (h - ol[i]) / dl[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0 > 0.0 ? t0 : std::numeric_limits<double>::infinity();
}

// Columns [x1, x2] of row y inside ellipse e (false if the row misses it).
bool ellipse_row(const ImageEllipse& e, double y, double& x1, double& x2) {
  const double c = std::cos(e.angle_rad), s = std::sin(e.angle_rad);
  const double ia = 1.0 / (e.semi_major_px * e.semi_major_px);
  const double ib = 1.0 / (e.semi_minor_px * e.semi_minor_px);
  const double dy = y - e.center.y();
  const double P = c * c * ia + s * s * ib;
  const double Q = 2.0 * c * s * (ia - ib) * dy;
  const double R = (s * s * ia + c * c * ib) * dy * dy - 1.0;
  const double disc = Q * Q - 4.0 * P * R;
  if (disc < 0.0) return false;
  const double r = std::sqrt(disc);
  x1 = e.center.x() + (-Q - r) / (2.0 * P);
  x2 = e.center.x() + (-Q + r) / (2.0 * P);
  return true;
}

// Which cause an event is credited to. Each input change leaves its contrast (new minus old
// nominal level) outstanding against its cause; an event is credited to the cause with the
// largest outstanding contrast of the event's sign, and pays one threshold off it. Two causes
// are tracked per pixel (the pair that matters: a body edge passing under a rotor disc, a ball in
// front of the blades); a third replaces the one with less outstanding.
struct Credit {
  std::uint32_t label[2] = {0, 0};
  float owed[2] = {0.0f, 0.0f};

  void add(std::uint32_t l, float delta) {
    for (int i = 0; i < 2; ++i) {
      if (label[i] == l) {
        owed[i] += delta;
        return;
      }
    }
    const int k = std::fabs(owed[0]) <= std::fabs(owed[1]) ? 0 : 1;
    label[k] = l;
    owed[k] = delta;
  }
  // Label for an event of polarity `on` paying `c`; `fallback` if no cause owes that sign.
  std::uint32_t take(bool on, float c, std::uint32_t fallback) {
    const float s = on ? 1.0f : -1.0f;
    int k = -1;
    for (int i = 0; i < 2; ++i) {
      if (s * owed[i] > 0.0f && (k < 0 || s * owed[i] > s * owed[k])) k = i;
    }
    if (k < 0) return fallback;
    owed[k] -= s * c;
    return label[k];
  }
};

// One event of a step, before sorting.
struct StepEvent {
  std::int64_t t_us;
  std::uint16_t x, y;
  std::uint8_t p;
  std::uint32_t label;
};

// A boundary inside a pixel's step: the composite may change here.
struct Boundary {
  float t;
  float rise;
  std::uint32_t label;
};

}  // namespace

// ---------------------------------------------------------------------------------------------

SnapshotFunction world_snapshots(const scenario::World& world) {
  return [&world](double t_s) {
    SceneSnapshot s;
    {
      DroneView d;
      d.id = scenario::kTargetDroneId;
      d.target = true;
      d.state = world.drone(t_s);
      d.size_m = world.drone_model().size_m;
      d.reflectance = world.drone_model().reflectance;
      s.drones.push_back(std::move(d));
    }
    const auto others = world.other_drones(t_s);
    for (std::size_t k = 0; k < others.size(); ++k) {
      DroneView d;
      d.id = others[k].id;
      d.target = false;
      d.state = others[k];
      d.size_m = world.other_drone_models()[k].size_m;
      d.reflectance = world.other_drone_models()[k].reflectance;
      s.drones.push_back(d);
    }
    const auto& configs = world.config().distractors;
    for (const scenario::DistractorState& ds : world.distractors(t_s)) {
      const int source = ds.id / scenario::kDistractorIdStride - 1;
      switch (ds.kind) {
        case scenario::DistractorKind::kTennisBall:
        case scenario::DistractorKind::kFootball:
          if (ds.active) s.balls.push_back({ds.id, ds.p_W, ds.size_m, ds.reflectance});
          break;
        case scenario::DistractorKind::kBird:
          if (ds.active) {
            const auto& det = std::get<scenario::BirdDetail>(ds.detail);
            s.birds.push_back({ds.id, ds.p_W, ds.v_W, ds.size_m, det.body_length_m,
                               det.wing_phase_rad, ds.reflectance});
          }
          break;
        case scenario::DistractorKind::kBlinkingLight: {
          const auto& cfg = std::get<scenario::BlinkingLightConfig>(configs.at(source));
          s.lights.push_back({ds.id, cfg.position_m, cfg.diameter_m, cfg.frequency_hz,
                              cfg.duty_cycle, cfg.phase_cycles, cfg.intensity});
          break;
        }
        case scenario::DistractorKind::kShadow: {
          const auto& cfg = std::get<scenario::ShadowConfig>(configs.at(source));
          s.shadows.push_back({ds.id, cfg.surface == scenario::ShadowSurface::kCeiling,
                               cfg.height_m, cfg.edge_start_m, cfg.velocity_mps, cfg.start_time_s,
                               cfg.end_time_s, cfg.darkness});
          break;
        }
        case scenario::DistractorKind::kDrone:
          break;  // drawn from other_drones()
      }
    }
    s.occluder = world.occluder(t_s);
    return s;
  };
}

// ---------------------------------------------------------------------------------------------

struct EventCameraSimulator::Impl {
  Impl(SnapshotFunction fn, scenario::Scene sc, const geometry::Calibration& cal, SimParams prm,
       std::uint64_t sd);

  // --- radiometry and sensor constants
  double level_of(double lux) const { return std::log(lux + p.photoreceptor.dark_lux); }
  double cutoff_of(double lux) const {
    if (!p.photoreceptor.enabled) return 0.0;
    const double f =
        p.photoreceptor.cutoff_hz * std::pow(std::max(lux, 1e-9) / p.photoreceptor.reference_lux,
                                             p.photoreceptor.intensity_exponent);
    return std::clamp(f, p.photoreceptor.min_cutoff_hz, p.photoreceptor.max_cutoff_hz);
  }
  double tau_of(double lux) const {
    const double f = cutoff_of(lux);
    return f > 0.0 ? 1e6 / (kTwoPi * f) : 0.0;
  }
  // Shot noise of one stretch: 1 / sqrt(electrons collected over one time constant).
  double sigma_of(double lux, double tau_us) const {
    if (!p.shot_noise.enabled) return 0.0;
    const double window_s = std::max(tau_us, 1000.0) * 1e-6;
    const double electrons = p.shot_noise.electrons_per_lux_s * std::max(lux, 1e-9) * window_s;
    return 1.0 / std::sqrt(electrons);
  }
  Look look_of(double lux) const {
    const double tau = tau_of(lux);
    return {static_cast<float>(level_of(lux)), static_cast<float>(tau),
            static_cast<float>(sigma_of(lux, tau))};
  }
  double underside_of(double reflectance) const { return reflectance * under_lux; }

  void init_tables();
  void start(double t_us);
  void run_step(double ta, double tb);

  // Layers: each appends records for the pixels it covers in the current step.
  void draw_rotors(const DroneView& a, const DroneView& b, double B);
  void draw_body(const DroneView& a, const DroneView& b, double B);
  void draw_ball(const BallView& a, const BallView& b, double B);
  void draw_bird(const BirdView& a, const BirdView& b, double B);
  void draw_light(const LightView& l, double ta, double tb);
  void touch_shadow_changes(const ShadowView& s, double ta, double tb);
  // Edge records of a silhouette from signed distances at both step ends.
  void edge_record(std::uint32_t pix, float sd_a, float sd_b, float px_m, float depth,
                   const Look& look, std::uint32_t label, double B);

  // Marks a pixel for this step. Pixels are then processed in raster order (a bitmap, not a
  // list), so the per-pixel arrays are walked forwards; head[] counts the pixel's records.
  void touch(std::uint32_t pix) {
    std::uint64_t& word = touched[pix >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (pix & 63);
    if (!(word & bit)) {
      word |= bit;
      head[pix] = 0;
    }
  }
  void add_record(std::uint32_t pix, float t0, float t1, float depth, const Look& look,
                  float rise_in, float rise_out, std::uint32_t label) {
    touch(pix);
    ++head[pix];
    records.push_back(
        {t0, t1, look.level, depth, rise_in, rise_out, look.tau_us, look.sigma, label, pix});
  }

  void process_pixel(std::uint32_t pix, const Record* recs, int nr, double ta, double tb,
                     bool init);
  Look background_look(std::uint32_t pix, double t_us) const;
  bool shadowed(std::uint32_t pix, const ShadowView& s, double t_us, double* cross_us) const;
  bool hidden(std::uint32_t pix, std::uint32_t label, double t_us) const;
  void add_noise(double ta, double tb);

  std::pair<int, int> bbox_x(double lo, double hi) const {
    return {std::max(0, static_cast<int>(std::floor(lo)) - 2),
            std::min(width - 1, static_cast<int>(std::ceil(hi)) + 2)};
  }
  std::pair<int, int> bbox_y(double lo, double hi) const {
    return {std::max(0, static_cast<int>(std::floor(lo)) - 2),
            std::min(height - 1, static_cast<int>(std::ceil(hi)) + 2)};
  }
  // Image bounding box of E-frame points; false if any is behind the camera or all are outside.
  bool bbox_of(const std::vector<Eigen::Vector3d>& pts_E, int& x0, int& x1, int& y0, int& y1) const;

  // --- configuration
  SnapshotFunction snapshots;
  scenario::Scene scene;
  geometry::Calibration calib;
  geometry::PinholeCamera camera;
  SimParams p;
  std::uint64_t seed;
  int width, height;
  std::size_t n_pix;
  Eigen::Isometry3d T_WE, T_EW;
  double scene_lux, under_lux;
  double focal_px;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  bool pinhole_only = true;  // no lens distortion: discs project to exact ellipses
  double ba_rate_hz;
  std::uint64_t key_shot, key_ba, key_hot;

  // --- per-pixel tables
  std::vector<float> ray_x, ray_y;  // normalised ray of the pixel centre (x_n, y_n, 1) in E
  std::vector<float> bg_lux;        // static background, white-equivalent lux
  std::vector<Look> bg_look;
  std::vector<PixelThresholds> thr;
  std::vector<PixelState> px;
  std::vector<Credit> credit;
  std::vector<std::uint64_t> touched;  // bitmap of the pixels of the current step
  std::vector<std::int32_t> head;
  std::vector<std::pair<std::uint32_t, double>> hot;

  // --- run state
  bool started = false;
  bool first_step = false;
  std::int64_t expected_begin_us = 0;
  double done_us = 0.0;  // steps processed up to here
  std::uint32_t step_id = 0;
  std::optional<SceneSnapshot> snap_a;
  double snap_a_t = -1.0;
  SceneSnapshot snap_b;
  double step_ta = 0.0, step_B = 0.0;
  std::vector<Record> records, grouped;
  std::vector<std::uint32_t> carry, carried;
  std::vector<ShadowView> live_shadows;  // shadows present at some time of the current step
  std::vector<StepEvent> step_events, sorted_events, buffer;
  std::vector<std::uint32_t> bucket;
  std::size_t buffer_read = 0;
  // occlusion of the target in the current step: its two planes at both ends, the occluder's
  // normal in E and its offsets h = n_E . p_E + off at both ends.
  bool occlusion_on = false;
  Frame occ_body_a{}, occ_body_b{}, occ_rotor_a{}, occ_rotor_b{};
  Eigen::Vector3f occ_n_E = Eigen::Vector3f::Zero();
  float occ_off_a = 0.0f, occ_off_b = 0.0f;
  std::vector<Shape> shapes;  // scratch
  std::optional<RainModel> rain;  // the scene's rain, laid over the rendered events
  std::vector<RainEvent> rain_events;
};

EventCameraSimulator::Impl::Impl(SnapshotFunction fn, scenario::Scene sc,
                                 const geometry::Calibration& cal, SimParams prm, std::uint64_t sd)
    : snapshots(std::move(fn)),
      scene(std::move(sc)),
      calib(cal),
      camera(cal.camera),
      p(prm),
      seed(sd),
      width(cal.camera.width),
      height(cal.camera.height) {
  if (width <= 0 || height <= 0 || width > 4096 || height > 4096) {
    throw std::invalid_argument("simulated camera: bad image size");
  }
  if (p.time_step_us <= 0) throw std::invalid_argument("simulated camera: time_step_us <= 0");
  n_pix = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  T_WE = calib.T_WE;
  T_EW = T_WE.inverse();
  scene_lux = scene.illuminance_lux;
  const scenario::Plane* ground = scene.find_plane("ground");
  under_lux = scene.environment == scenario::Environment::kIndoor
                  ? scene_lux * p.radiometry.indoor_underside_lighting
                  : scene_lux * (ground ? ground->reflectance : 0.2);
  focal_px = 0.5 * (calib.camera.fx + calib.camera.fy);
  K << calib.camera.fx, 0.0, calib.camera.cx, 0.0, calib.camera.fy, calib.camera.cy, 0.0, 0.0, 1.0;
  pinhole_only = std::all_of(calib.camera.distortion.begin(), calib.camera.distortion.end(),
                             [](double k) { return k == 0.0; });
  ba_rate_hz = p.background_activity.rate_hz *
               std::pow(p.background_activity.reference_lux / std::max(scene_lux, 1e-3),
                        p.background_activity.illumination_exponent);
  key_shot = detail::stream_key(seed, "camera.shot_noise");
  key_ba = detail::stream_key(seed, "camera.background_activity");
  key_hot = detail::stream_key(seed, "camera.hot_pixels.events");
  if (scene.rain) {
    // A drop shows the ground below it against the sky behind it.
    const double sky = p.radiometry.sky_luminance_factor * scene_lux;
    const double contrast = std::clamp(1.0 - under_lux / std::max(sky, 1e-9), 1e-3, 1.0);
    rain.emplace(*scene.rain, calib.camera, contrast, p.pixel.contrast_off,
                 detail::stream_key(seed, "camera.rain"));
  }
  init_tables();
}

void EventCameraSimulator::Impl::init_tables() {
  ray_x.resize(n_pix);
  ray_y.resize(n_pix);
  bg_lux.resize(n_pix);
  bg_look.resize(n_pix);
  thr.resize(n_pix);
  px.resize(n_pix);
  credit.resize(n_pix);
  touched.assign((n_pix + 63) / 64, 0);
  head.assign(n_pix, -1);

  const Eigen::Matrix3d R_WE = T_WE.linear();
  const Eigen::Vector3d o = T_WE.translation();
  const bool indoor = scene.environment == scenario::Environment::kIndoor;
  const std::uint64_t key_thr = detail::stream_key(seed, "camera.thresholds");
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * width + x;
      // OpenCV convention: integer pixel coordinates are pixel centres.
      const Eigen::Vector3d ray = camera.back_project(Eigen::Vector2d(x, y));
      const Eigen::Vector3d m = ray / ray.z();
      ray_x[i] = static_cast<float>(m.x());
      ray_y[i] = static_cast<float>(m.y());

      // Static background: nearest opaque surface, then the mesh in front of it.
      const Eigen::Vector3d d = R_WE * m;
      double t_hit = std::numeric_limits<double>::infinity();
      double lux = p.radiometry.sky_luminance_factor * scene_lux;  // open sky
      for (const scenario::Plane& pl : scene.planes) {
        const double den = pl.normal_W.dot(d);
        if (std::abs(den) < 1e-12) continue;
        const double t = pl.normal_W.dot(pl.point_W - o) / den;
        if (t <= 1e-6 || t >= t_hit) continue;
        const Eigen::Vector3d q = o + t * d - pl.point_W;
        const Eigen::Vector3d v_W = pl.normal_W.cross(pl.u_W);
        if (std::abs(q.dot(pl.u_W)) > pl.half_extent_m.x() ||
            std::abs(q.dot(v_W)) > pl.half_extent_m.y()) {
          continue;
        }
        t_hit = t;
        lux = pl.reflectance * (indoor || pl.normal_W.z() >= 0.0 ? scene_lux : under_lux);
      }
      for (const scenario::Box& b : scene.boxes) {
        const double t = ray_box(o, d, b);
        if (t < t_hit) {
          t_hit = t;
          lux = b.reflectance * (indoor ? scene_lux : under_lux);
        }
      }
      if (scene.ceiling_mesh && d.z() > 1e-9) {
        const scenario::CeilingMesh& mesh = *scene.ceiling_mesh;
        const double t = (mesh.height_m - o.z()) / d.z();
        const Eigen::Vector3d q = o + t * d;
        if (t > 0.0 && t < t_hit && std::abs(q.x()) <= mesh.half_extent_m.x() &&
            std::abs(q.y()) <= mesh.half_extent_m.y()) {
          // The pixel's footprint on the mesh, one pixel wide along each axis.
          const double foot = t * d.norm() / focal_px;
          const double cx = band_coverage(q.x() - 0.5 * foot, q.x() + 0.5 * foot, mesh.cell_m,
                                          mesh.wire_diameter_m);
          const double cy = band_coverage(q.y() - 0.5 * foot, q.y() + 0.5 * foot, mesh.cell_m,
                                          mesh.wire_diameter_m);
          const double cover = 1.0 - (1.0 - cx) * (1.0 - cy);
          lux = cover * mesh.reflectance * (indoor ? scene_lux : under_lux) + (1.0 - cover) * lux;
        }
      }
      bg_lux[i] = static_cast<float>(lux);
      bg_look[i] = look_of(lux);

      // Threshold mismatch: Box-Muller from two hashes per polarity.
      auto gauss = [&](std::uint64_t which) {
        const std::uint64_t h1 = detail::hash_key(key_thr, i, which, 1);
        const std::uint64_t h2 = detail::hash_key(key_thr, i, which, 2);
        const double u1 = 1.0 - detail::to_unit(h1);  // (0, 1]
        const double u2 = detail::to_unit(h2);
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
      };
      const double s = p.pixel.mismatch_sigma;
      thr[i].on = static_cast<float>(p.pixel.contrast_on * std::max(0.25, 1.0 + s * gauss(0)));
      thr[i].off = static_cast<float>(p.pixel.contrast_off * std::max(0.25, 1.0 + s * gauss(1)));
    }
  }

  // Hot pixels: distinct positions, log-uniform rates.
  detail::Rng rng(detail::stream_key(seed, "camera.hot_pixels"));
  const int count = std::min<int>(p.hot_pixels.count, static_cast<int>(n_pix / 2));
  std::vector<std::uint32_t> taken;
  while (static_cast<int>(hot.size()) < count) {
    const auto pix = static_cast<std::uint32_t>(rng.next() % n_pix);
    if (std::find(taken.begin(), taken.end(), pix) != taken.end()) continue;
    taken.push_back(pix);
    const double lo = std::max(p.hot_pixels.min_rate_hz, 1e-6);
    const double hi = std::max(p.hot_pixels.max_rate_hz, lo);
    const double rate = lo * std::pow(hi / lo, rng.uniform());
    hot.emplace_back(pix, rate);
  }
}

bool EventCameraSimulator::Impl::bbox_of(const std::vector<Eigen::Vector3d>& pts_E, int& x0,
                                         int& x1, int& y0, int& y1) const {
  double lx = 1e300, hx = -1e300, ly = 1e300, hy = -1e300;
  for (const Eigen::Vector3d& q : pts_E) {
    if (q.z() <= 1e-3) return false;
    const auto px_opt = camera.project(q);
    if (!px_opt) return false;
    lx = std::min(lx, px_opt->x());
    hx = std::max(hx, px_opt->x());
    ly = std::min(ly, px_opt->y());
    hy = std::max(hy, px_opt->y());
  }
  if (hx < -3 || lx > width + 2 || hy < -3 || ly > height + 2) return false;
  std::tie(x0, x1) = bbox_x(lx, hx);
  std::tie(y0, y1) = bbox_y(ly, hy);
  return x0 <= x1 && y0 <= y1;
}

// --- shadows ----------------------------------------------------------------------------------

bool EventCameraSimulator::Impl::shadowed(std::uint32_t pix, const ShadowView& s, double t_us,
                                          double* cross_us) const {
  // Where the pixel's ray meets the shadowed surface; the edge passes it at
  //   t_c = start + (q - e0) . v / |v|^2, and the shadow lies behind the edge.
  const Eigen::Vector3d m(ray_x[pix], ray_y[pix], 1.0);
  const Eigen::Vector3d d = T_WE.linear() * m;
  const Eigen::Vector3d& o = T_WE.translation();
  if (!s.on_ceiling || d.z() <= 1e-9) {
    if (cross_us) *cross_us = std::numeric_limits<double>::infinity();
    return false;
  }
  const double t = (s.height_m - o.z()) / d.z();
  const Eigen::Vector2d q(o.x() + t * d.x(), o.y() + t * d.y());
  const double v2 = s.velocity_mps.squaredNorm();
  const double tc_s = s.start_s + (q - s.edge_start_m).dot(s.velocity_mps) / std::max(v2, 1e-12);
  if (cross_us) *cross_us = tc_s * 1e6;
  const double t_s = t_us * 1e-6;
  return t_s >= s.start_s && t_s < s.end_s && t_s >= tc_s;
}

Look EventCameraSimulator::Impl::background_look(std::uint32_t pix, double t_us) const {
  if (snap_b.shadows.empty()) return bg_look[pix];
  double factor = 1.0;
  for (const ShadowView& s : snap_b.shadows) {
    if (shadowed(pix, s, t_us, nullptr)) factor *= 1.0 - s.darkness;
  }
  if (factor == 1.0) return bg_look[pix];
  return look_of(bg_lux[pix] * factor);
}

void EventCameraSimulator::Impl::touch_shadow_changes(const ShadowView& s, double ta, double tb) {
  if (!s.on_ceiling) return;
  const double start_us = s.start_s * 1e6, end_us = s.end_s * 1e6;
  // Appearing or vanishing inside the step: every pixel in the shadow changes.
  for (const double t_switch : {start_us, end_us}) {
    if (t_switch >= ta && t_switch < tb) {
      const double probe = t_switch == start_us ? t_switch : t_switch - 1e-3;
      for (std::uint32_t i = 0; i < n_pix; ++i) {
        if (shadowed(i, s, probe, nullptr)) touch(i);
      }
    }
  }
  // The edge sweeping: per row, the pixels between the edge's positions at both ends.
  const double t1 = std::max(ta, start_us), t2 = std::min(tb, end_us);
  if (t2 <= t1) return;
  for (int y = 0; y < height; ++y) {
    const std::uint32_t row = static_cast<std::uint32_t>(y) * width;
    double c0 = 0.0, c1 = 0.0;
    shadowed(row, s, t1, &c0);
    shadowed(row + width - 1, s, t1, &c1);
    // Crossing times are affine in x for a pinhole looking at a plane only without distortion,
    // so bracket generously: the pixels whose crossing time falls in [t1, t2) by linear
    // interpolation of the row's end values, widened by 3 px.
    if (c0 == c1) {
      if (c0 >= t1 && c0 < t2) {
        for (int x = 0; x < width; ++x) touch(row + x);
      }
      continue;
    }
    const double slope = (c1 - c0) / (width - 1);
    double xa = (t1 - c0) / slope, xb = (t2 - c0) / slope;
    if (xa > xb) std::swap(xa, xb);
    const int x0 = std::max(0, static_cast<int>(std::floor(xa)) - 3);
    const int x1 = std::min(width - 1, static_cast<int>(std::ceil(xb)) + 3);
    for (int x = x0; x <= x1; ++x) touch(row + x);
  }
}

// --- layers -----------------------------------------------------------------------------------

void EventCameraSimulator::Impl::draw_rotors(const DroneView& a, const DroneView& b, double B) {
  const Eigen::Matrix3d R_EW = T_EW.linear();
  const Eigen::Matrix3d Ra = R_EW * a.state.q_WD.toRotationMatrix();
  const Eigen::Matrix3d Rb = R_EW * b.state.q_WD.toRotationMatrix();
  const Look look = look_of(underside_of(a.reflectance));
  const std::size_t n = std::min(a.state.rotors.size(), b.state.rotors.size());
  std::vector<Eigen::Vector3d> rim;
  for (std::size_t ri = 0; ri < n; ++ri) {
    const scenario::RotorState& ra = a.state.rotors[ri];
    const scenario::RotorState& rb = b.state.rotors[ri];
    const Frame fa = make_frame(T_EW * ra.hub_W, Ra);
    const Frame fb = make_frame(T_EW * rb.hub_W, Rb);
    const double R = ra.radius_m;
    rim.clear();
    for (int k = 0; k < 16; ++k) {
      const double th = kTwoPi * k / 16.0;
      // The rim polygon's vertices; scaled by 1/cos(pi/16) so it contains the circle.
      const double r = R / std::cos(kPi / 16.0);
      rim.push_back((T_EW * ra.hub_W) + r * (std::cos(th) * Ra.col(0) + std::sin(th) * Ra.col(1)));
      rim.push_back((T_EW * rb.hub_W) + r * (std::cos(th) * Rb.col(0) + std::sin(th) * Rb.col(1)));
    }
    int x0, x1, y0, y1;
    if (!bbox_of(rim, x0, x1, y0, y1)) continue;
    // Without lens distortion the disc's image is exactly an ellipse: visit only the columns
    // inside it (at either end of the step, widened by 2 px) instead of the whole box.
    ImageEllipse ea, eb;
    if (pinhole_only) {
      ea = project_disc(K, T_EW * ra.hub_W, Ra.col(2), R);
      eb = project_disc(K, T_EW * rb.hub_W, Rb.col(2), R);
      for (ImageEllipse* e : {&ea, &eb}) {
        e->semi_major_px += 2.0;
        e->semi_minor_px += 2.0;
      }
    }
    const bool use_rows = pinhole_only && ea.valid && eb.valid;

    const std::uint32_t label =
        a.target ? pack_label(EventSource::kPropeller, static_cast<std::uint8_t>(ri), a.id)
                 : pack_label(EventSource::kOtherDrone, static_cast<std::uint8_t>(ri), a.id);
    const float Rf = static_cast<float>(R);
    const float r_hub = static_cast<float>(p.drone.hub_radius_fraction * R);
    const float c_root = static_cast<float>(p.drone.root_chord_fraction * R);
    const float c_tip = static_cast<float>(p.drone.tip_chord_fraction * R);
    const float chord_slope = Rf > r_hub ? (c_tip - c_root) / (Rf - r_hub) : 0.0f;
    const float spin = ra.spin == scenario::SpinDirection::kCounterClockwise ? 1.0f : -1.0f;
    const int blades = std::max(1, ra.blade_count);
    const float P = static_cast<float>(kTwoPi / blades);
    const float omega = static_cast<float>(kTwoPi * ra.rev_per_s * 1e-6);  // [rad/us]
    const float phi_a = static_cast<float>(ra.blade_azimuth_D_rad);
    const float Bf = static_cast<float>(B);

    for (int y = y0; y <= y1; ++y) {
      int rx0 = x0, rx1 = x1;
      if (use_rows) {
        double a1, a2, b1, b2;
        const bool ha = ellipse_row(ea, y, a1, a2), hb = ellipse_row(eb, y, b1, b2);
        if (!ha && !hb) continue;
        const double lo = std::min(ha ? a1 : b1, hb ? b1 : a1);
        const double hi = std::max(ha ? a2 : b2, hb ? b2 : a2);
        rx0 = std::max(x0, static_cast<int>(std::floor(lo)));
        rx1 = std::min(x1, static_cast<int>(std::ceil(hi)));
      }
      for (int x = rx0; x <= rx1; ++x) {
        const std::uint32_t pix = static_cast<std::uint32_t>(y) * width + x;
        const float mx = ray_x[pix], my = ray_y[pix];
        float ua, va, sa, ub, vb, sb;
        if (!plane_coords(fa, mx, my, ua, va, sa) || !plane_coords(fb, mx, my, ub, vb, sb)) {
          continue;
        }
        const float rho = 0.5f * (std::sqrt(ua * ua + va * va) + std::sqrt(ub * ub + vb * vb));
        if (rho < r_hub || rho > Rf) continue;
        // Pixel azimuth on the disc at both ends, interpolated; the blade's angle past it,
        // psi = spin (phi - alpha), grows at Omega = omega - spin dalpha/dt.
        const float alpha_a = fast_atan2(va, ua);
        const float dalpha = wrap_pi(fast_atan2(vb, ub) - alpha_a);
        const float omega_rel = omega - spin * dalpha / Bf;
        if (!(omega_rel > 0.0f)) continue;
        const float w = std::min((c_root + chord_slope * (rho - r_hub)) / rho, 0.9f * P);
        float psi = spin * (phi_a - alpha_a);
        psi -= P * std::floor(psi / P);  // [0, P)
        // Covered while psi is within w/2 of a multiple of P.
        for (int k = 0;; ++k) {
          const float t_on = (static_cast<float>(k) * P - 0.5f * w - psi) / omega_rel;
          if (t_on >= Bf) break;
          const float t_off = (static_cast<float>(k) * P + 0.5f * w - psi) / omega_rel;
          if (t_off <= 0.0f) continue;
          add_record(pix, std::max(t_on, 0.0f), std::min(t_off, Bf), 0.5f * (sa + sb), look, 0.0f,
                     0.0f, label);
        }
      }
    }
  }
}

void EventCameraSimulator::Impl::edge_record(std::uint32_t pix, float sd_a, float sd_b, float px_m,
                                             float depth, const Look& look, std::uint32_t label,
                                             double B) {
  const bool in_a = sd_a < 0.0f, in_b = sd_b < 0.0f;
  const float Bf = static_cast<float>(B);
  if (in_a && in_b) {
    add_record(pix, 0.0f, Bf, depth, look, 0.0f, 0.0f, label);
    return;
  }
  if (!in_a && !in_b) return;
  // The edge passes the pixel centre where the interpolated distance is zero; its ramp lasts
  // as long as the edge takes to cross one pixel.
  const float dsd = sd_a - sd_b;
  const float tx = Bf * sd_a / dsd;
  const float rise = std::min(Bf, Bf * px_m / std::fabs(dsd));
  if (in_a) {
    add_record(pix, 0.0f, tx, depth, look, 0.0f, rise, label);
  } else {
    add_record(pix, tx, Bf, depth, look, rise, 0.0f, label);
  }
}

void EventCameraSimulator::Impl::draw_body(const DroneView& a, const DroneView& b, double B) {
  const Eigen::Matrix3d R_EW = T_EW.linear();
  const Eigen::Matrix3d Ra = R_EW * a.state.q_WD.toRotationMatrix();
  const Eigen::Matrix3d Rb = R_EW * b.state.q_WD.toRotationMatrix();
  const double h = 0.5 * a.size_m.z();
  // The silhouette lies in the body's bottom plane (the face nearest the camera).
  const Eigen::Vector3d ca = T_EW * (a.state.p_W + a.state.q_WD * Eigen::Vector3d(0, 0, -h));
  const Eigen::Vector3d cb = T_EW * (b.state.p_W + b.state.q_WD * Eigen::Vector3d(0, 0, -h));
  const Frame fa = make_frame(ca, Ra), fb = make_frame(cb, Rb);

  shapes.clear();
  const float hx = static_cast<float>(0.5 * p.drone.fuselage_length_fraction * a.size_m.x());
  const float hy = static_cast<float>(0.5 * p.drone.fuselage_width_fraction * a.size_m.y());
  if (hx > 0.0f && hy > 0.0f) shapes.push_back({Shape::kBox, hx, hy, 0, 0, 0});
  const float arm_r = static_cast<float>(0.5 * p.drone.arm_width_m);
  const Eigen::Matrix3d R_DW = a.state.q_WD.toRotationMatrix().transpose();
  for (const scenario::RotorState& r : a.state.rotors) {
    const Eigen::Vector3d hub_D = R_DW * (r.hub_W - a.state.p_W);
    const float ux = static_cast<float>(hub_D.x()), uy = static_cast<float>(hub_D.y());
    if (arm_r > 0.0f) shapes.push_back({Shape::kCapsule, 0.0f, 0.0f, ux, uy, arm_r});
    const float rm = static_cast<float>(p.drone.hub_radius_fraction * r.radius_m);
    if (rm > 0.0f) shapes.push_back({Shape::kCircle, ux, uy, 0, 0, rm});
  }
  if (shapes.empty()) return;

  // Bounding box from the footprint's corners at both ends.
  std::vector<Eigen::Vector3d> corners;
  for (const double sx : {-0.5, 0.5}) {
    for (const double sy : {-0.5, 0.5}) {
      const Eigen::Vector3d off(sx * a.size_m.x(), sy * a.size_m.y(), 0.0);
      corners.push_back(ca + Ra * off);
      corners.push_back(cb + Rb * off);
    }
  }
  int x0, x1, y0, y1;
  if (!bbox_of(corners, x0, x1, y0, y1)) return;

  const std::uint32_t label = a.target ? pack_label(EventSource::kDroneBody, kNoRotor, a.id)
                                       : pack_label(EventSource::kOtherDrone, kNoRotor, a.id);
  const Look look = look_of(underside_of(a.reflectance));
  const float inv_f = static_cast<float>(1.0 / focal_px);
  constexpr int kTile = 8;
  std::vector<int> candidates;
  for (int ty = y0; ty <= y1; ty += kTile) {
    for (int tx = x0; tx <= x1; tx += kTile) {
      const int ex = std::min(x1, tx + kTile - 1), ey = std::min(y1, ty + kTile - 1);
      const std::uint32_t cpix = static_cast<std::uint32_t>((ty + ey) / 2) * width + (tx + ex) / 2;
      float ua, va, sa, ub, vb, sb;
      if (!plane_coords(fa, ray_x[cpix], ray_y[cpix], ua, va, sa) ||
          !plane_coords(fb, ray_x[cpix], ray_y[cpix], ub, vb, sb)) {
        continue;
      }
      // Tile radius on the plane [m], with slack for tilt and perspective.
      const float reach = 1.5f * 0.7072f * kTile * std::max(sa, sb) * inv_f;
      bool inside = false;
      candidates.clear();
      for (int k = 0; k < static_cast<int>(shapes.size()); ++k) {
        const float da = shapes[k].sd(ua, va), db = shapes[k].sd(ub, vb);
        if (da < -reach && db < -reach) {
          inside = true;
          break;
        }
        if (std::min(da, db) < reach) candidates.push_back(k);
      }
      if (!inside && candidates.empty()) continue;
      for (int y = ty; y <= ey; ++y) {
        for (int x = tx; x <= ex; ++x) {
          const std::uint32_t pix = static_cast<std::uint32_t>(y) * width + x;
          float pua, pva, psa, pub, pvb, psb;
          if (!plane_coords(fa, ray_x[pix], ray_y[pix], pua, pva, psa) ||
              !plane_coords(fb, ray_x[pix], ray_y[pix], pub, pvb, psb)) {
            continue;
          }
          if (inside) {
            add_record(pix, 0.0f, static_cast<float>(B), psa, look, 0.0f, 0.0f, label);
            continue;
          }
          float sd_a = 1e9f, sd_b = 1e9f;
          for (const int k : candidates) {
            sd_a = std::min(sd_a, shapes[k].sd(pua, pva));
            sd_b = std::min(sd_b, shapes[k].sd(pub, pvb));
          }
          edge_record(pix, sd_a, sd_b, psa * inv_f, psa, look, label, B);
        }
      }
    }
  }
}

void EventCameraSimulator::Impl::draw_ball(const BallView& a, const BallView& b, double B) {
  const Eigen::Vector3d ca = T_EW * a.p_W, cb = T_EW * b.p_W;
  const double R = 0.5 * a.diameter_m;
  if (ca.z() <= R + 1e-3 || cb.z() <= R + 1e-3) return;
  std::vector<Eigen::Vector3d> pts;
  for (const Eigen::Vector3d& c : {ca, cb}) {
    for (const double sx : {-1.0, 1.0}) {
      for (const double sy : {-1.0, 1.0}) pts.push_back(c + Eigen::Vector3d(sx * R, sy * R, -R));
    }
  }
  int x0, x1, y0, y1;
  if (!bbox_of(pts, x0, x1, y0, y1)) return;
  const std::uint32_t label = pack_label(EventSource::kDistractor, kNoRotor, a.id);
  const Look look = look_of(underside_of(a.reflectance));
  const Eigen::Vector3f fa = ca.cast<float>(), fb = cb.cast<float>();
  const float Rf = static_cast<float>(R);
  const float inv_f = static_cast<float>(1.0 / focal_px);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const std::uint32_t pix = static_cast<std::uint32_t>(y) * width + x;
      const Eigen::Vector3f m(ray_x[pix], ray_y[pix], 1.0f);
      const float inv_len = 1.0f / m.norm();
      // Distance from the ray to the centre, minus the radius.
      const float pa = fa.dot(m) * inv_len, pb = fb.dot(m) * inv_len;
      const float sd_a = std::sqrt(std::max(fa.squaredNorm() - pa * pa, 0.0f)) - Rf;
      const float sd_b = std::sqrt(std::max(fb.squaredNorm() - pb * pb, 0.0f)) - Rf;
      if (sd_a >= 0.0f && sd_b >= 0.0f) continue;
      const float depth = pa * inv_len;  // Z of the closest point, near enough for ordering
      edge_record(pix, sd_a, sd_b, pa * inv_f, depth - Rf, look, label, B);
    }
  }
}

void EventCameraSimulator::Impl::draw_bird(const BirdView& a, const BirdView& b, double B) {
  // Seen from below: a body capsule along the heading and a wing capsule across it whose
  // visible half-span is (wingspan / 2) |cos(wing phase)|, both in the bird's horizontal plane.
  const Eigen::Matrix3d R_EW = T_EW.linear();
  auto frame_of = [&](const BirdView& v) {
    Eigen::Vector3d hdg(v.v_W.x(), v.v_W.y(), 0.0);
    if (hdg.norm() < 1e-9) hdg = Eigen::Vector3d::UnitX();
    hdg.normalize();
    Eigen::Matrix3d R_WB;
    R_WB.col(0) = hdg;
    R_WB.col(1) = Eigen::Vector3d::UnitZ().cross(hdg);
    R_WB.col(2) = Eigen::Vector3d::UnitZ();
    return make_frame(T_EW * v.p_W, R_EW * R_WB);
  };
  const Frame fa = frame_of(a), fb = frame_of(b);
  const float L = static_cast<float>(a.body_length_m);
  const float span_a =
      static_cast<float>(0.5 * a.wingspan_m * std::abs(std::cos(a.wing_phase_rad)));
  const float span_b =
      static_cast<float>(0.5 * b.wingspan_m * std::abs(std::cos(b.wing_phase_rad)));
  const double ext = 0.5 * std::max(a.wingspan_m, a.body_length_m);
  std::vector<Eigen::Vector3d> pts;
  for (const BirdView* v : {&a, &b}) {
    const Eigen::Vector3d c = T_EW * v->p_W;
    for (const double sx : {-1.0, 1.0}) {
      for (const double sy : {-1.0, 1.0}) pts.push_back(c + Eigen::Vector3d(sx * ext, sy * ext, 0));
    }
  }
  int x0, x1, y0, y1;
  if (!bbox_of(pts, x0, x1, y0, y1)) return;
  const std::uint32_t label = pack_label(EventSource::kDistractor, kNoRotor, a.id);
  const Look look = look_of(underside_of(a.reflectance));
  const float inv_f = static_cast<float>(1.0 / focal_px);
  auto sd = [&](float u, float v, float span) {
    return std::min(sd_capsule(u, v, -0.5f * L, 0.0f, 0.5f * L, 0.0f, L / 6.0f),
                    sd_capsule(u, v, 0.0f, -span, 0.0f, span, L / 4.0f));
  };
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const std::uint32_t pix = static_cast<std::uint32_t>(y) * width + x;
      float ua, va, sa, ub, vb, sb;
      if (!plane_coords(fa, ray_x[pix], ray_y[pix], ua, va, sa) ||
          !plane_coords(fb, ray_x[pix], ray_y[pix], ub, vb, sb)) {
        continue;
      }
      const float sd_a = sd(ua, va, span_a), sd_b = sd(ub, vb, span_b);
      if (sd_a >= 0.0f && sd_b >= 0.0f) continue;
      edge_record(pix, sd_a, sd_b, sa * inv_f, sa, look, label, B);
    }
  }
}

void EventCameraSimulator::Impl::draw_light(const LightView& l, double ta, double tb) {
  // On while frac(f t + phase) < duty: switching at cycles n (on) and n + duty (off).
  const double f = l.frequency_hz;
  if (!(f > 0.0)) return;
  std::vector<std::pair<float, float>> on;
  const double ca = f * ta * 1e-6 + l.phase_cycles, cb = f * tb * 1e-6 + l.phase_cycles;
  for (double n = std::floor(ca); n < cb; n += 1.0) {
    const double t_on = (n - l.phase_cycles) / f * 1e6,
                 t_off = (n + l.duty_cycle - l.phase_cycles) / f * 1e6;
    const double s = std::max(t_on, ta), e = std::min(t_off, tb);
    if (e > s) on.emplace_back(static_cast<float>(s - ta), static_cast<float>(e - ta));
  }
  if (on.empty()) return;
  const Eigen::Vector3d c = T_EW * l.p_W;
  const double R = 0.5 * l.diameter_m;
  std::vector<Eigen::Vector3d> pts;
  for (const double sx : {-1.0, 1.0}) {
    for (const double sy : {-1.0, 1.0}) pts.push_back(c + Eigen::Vector3d(sx * R, sy * R, 0));
  }
  int x0, x1, y0, y1;
  if (!bbox_of(pts, x0, x1, y0, y1)) return;
  const std::uint32_t label = pack_label(EventSource::kDistractor, kNoRotor, l.id);
  const Look look = look_of(l.intensity * scene_lux);
  const Eigen::Vector3f cf = c.cast<float>();
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const std::uint32_t pix = static_cast<std::uint32_t>(y) * width + x;
      const Eigen::Vector3f m(ray_x[pix], ray_y[pix], 1.0f);
      const float inv_len = 1.0f / m.norm();
      const float pr = cf.dot(m) * inv_len;
      if (cf.squaredNorm() - pr * pr > static_cast<float>(R * R)) continue;
      for (const auto& [s, e] : on) add_record(pix, s, e, pr * inv_len, look, 0.0f, 0.0f, label);
    }
  }
}

// --- the pixel's step ------------------------------------------------------------------------

bool EventCameraSimulator::Impl::hidden(std::uint32_t pix, std::uint32_t label, double t_us) const {
  // Where the target's surface meets the pixel's ray, at both ends of the step; the occluder's
  // signed distance is interpolated in time.
  const EventSource src = static_cast<EventSource>(label >> 28);
  const Frame& fa = src == EventSource::kPropeller ? occ_rotor_a : occ_body_a;
  const Frame& fb = src == EventSource::kPropeller ? occ_rotor_b : occ_body_b;
  const Eigen::Vector3f m(ray_x[pix], ray_y[pix], 1.0f);
  const float den_a = fa.n.dot(m), den_b = fb.n.dot(m);
  if (den_a == 0.0f || den_b == 0.0f) return false;
  const float ha = occ_n_E.dot(m) * (fa.d / den_a) + occ_off_a;
  const float hb = occ_n_E.dot(m) * (fb.d / den_b) + occ_off_b;
  const float w = static_cast<float>((t_us - step_ta) / step_B);
  return ha + (hb - ha) * w > 0.0f;
}

void EventCameraSimulator::Impl::process_pixel(std::uint32_t pix, const Record* recs, int nr,
                                               double ta, double tb, bool init) {
  PixelState& s = px[pix];
  const PixelThresholds& c = thr[pix];
  const float B = static_cast<float>(tb - ta);

  // The times the composite may change: its records' edges (few), then shadow edges.
  nr = std::min(nr, 32);
  std::array<Boundary, 80> bounds;
  int nb = 0;
  for (int i = 0; i < nr; ++i) {
    if (recs[i].t0 > 0.0f) bounds[nb++] = {recs[i].t0, recs[i].rise_in, recs[i].label};
    if (recs[i].t1 < B) bounds[nb++] = {recs[i].t1, recs[i].rise_out, recs[i].label};
  }
  // Shadows present during this step: where their edge crosses this pixel.
  std::array<double, 4> cross_us{};
  const int ns = std::min<int>(static_cast<int>(live_shadows.size()), 4);
  for (int k = 0; k < ns; ++k) {
    const ShadowView& sh = live_shadows[k];
    double& cross = cross_us[k];
    shadowed(pix, sh, ta, &cross);
    const std::uint32_t lab = pack_label(EventSource::kDistractor, kNoRotor, sh.id);
    // The edge's ramp: the time it takes to move one pixel's footprint on the surface.
    const double v = sh.velocity_mps.norm();
    const double foot = (sh.height_m - T_WE.translation().z()) / focal_px;
    const float rise = v > 0.0 ? static_cast<float>(std::min(1e6 * foot / v, 1e5)) : 0.0f;
    for (const double t : {sh.start_s * 1e6, cross, sh.end_s * 1e6}) {
      if (t > ta && t < tb && nb < 80) {
        bounds[nb++] = {static_cast<float>(t - ta), t == cross ? rise : 0.0f, lab};
      }
    }
  }
  // Insertion sort: a handful of boundaries.
  for (int i = 1; i < nb; ++i) {
    const Boundary b = bounds[i];
    int j = i - 1;
    for (; j >= 0 && bounds[j].t > b.t; --j) bounds[j + 1] = bounds[j];
    bounds[j + 1] = b;
  }

  // Composite at time t (from the step start): the nearest record covering it, else background.
  auto composite = [&](float t, Look& look, bool& covered, std::uint32_t& label) {
    const Record* best = nullptr;
    for (int i = 0; i < nr; ++i) {
      const Record* r = recs + i;
      if (r->t0 <= t && t < r->t1 && (!best || r->depth < best->depth)) best = r;
    }
    covered = best != nullptr;
    if (best) {
      look = {best->level, best->tau_us, best->sigma};
      label = best->label;
    } else if (ns == 0) {
      look = bg_look[pix];
    } else {
      const double ts = (ta + t) * 1e-6;
      double factor = 1.0;
      for (int k = 0; k < ns; ++k) {
        const ShadowView& sh = live_shadows[k];
        if (ts >= sh.start_s && ts < sh.end_s && ta + t >= cross_us[k]) factor *= 1.0 - sh.darkness;
      }
      look = factor == 1.0 ? bg_look[pix] : look_of(bg_lux[pix] * factor);
    }
  };

  const int x = static_cast<int>(pix % width), y = static_cast<int>(pix / width);
  Credit& cr = credit[pix];
  auto emit = [&](double t, bool on) {
    const std::uint32_t lab = cr.take(on, on ? c.on : c.off, s.label);
    if (occlusion_on && is_target_drone(unpack_label(lab)) && hidden(pix, lab, t)) return;
    step_events.push_back({static_cast<std::int64_t>(std::floor(t)), static_cast<std::uint16_t>(x),
                           static_cast<std::uint16_t>(y), static_cast<std::uint8_t>(on ? 1 : 0),
                           lab});
  };
  // A new input level at `t_abs`: shot noise drawn from (pixel, time), the ramp centred on the
  // edge's passage (clipped to this step and the pixel's own clock).
  auto change = [&](double t_abs, const Look& look, float rise, std::uint32_t label) {
    const double start = std::max({s.t_us, ta, t_abs - 0.5 * rise});
    const double rise_us = rise > 0.0f ? t_abs + 0.5 * rise - start : 0.0;
    advance_pixel(s, c, p.pixel.refractory_us, start, emit);
    float level = look.level;
    if (look.sigma > 0.0f) {
      const std::uint64_t h =
          detail::hash_key(key_shot, pix, static_cast<std::uint64_t>(std::llround(t_abs * 1e3)));
      level += look.sigma * static_cast<float>(detail::to_normal4(h));
    }
    set_pixel_input(s, level, rise_us, look.tau_us);
    cr.add(label, look.level - s.nominal);
    s.nominal = look.level;
    s.label = label;
  };

  Look look{};
  bool covered = false;
  std::uint32_t label = s.label;
  composite(0.0f, look, covered, label);
  if (!init && nb == 0 && look.level == s.nominal) {
    // Nothing changes in this step (a pixel deep inside a silhouette): the state stays lazy.
    if (pixel_pending(s, c)) advance_pixel(s, c, p.pixel.refractory_us, tb, emit);
    if (covered || pixel_pending(s, c)) carry.push_back(pix);
    return;
  }
  if (init) {
    reset_pixel(s, ta, look.level, look.tau_us);
    s.label = label;
    cr = Credit{};
  } else if (look.level != s.nominal) {
    change(ta, look, 0.0f, label);
  }
  for (int i = 0; i < nb; ++i) {
    std::uint32_t ignored = 0;
    composite(bounds[i].t, look, covered, ignored);
    if (look.level != s.nominal) change(ta + bounds[i].t, look, bounds[i].rise, bounds[i].label);
  }
  advance_pixel(s, c, p.pixel.refractory_us, tb, emit);
  if (covered || pixel_pending(s, c)) carry.push_back(pix);
}

void EventCameraSimulator::Impl::add_noise(double ta, double tb) {
  const auto step_index = static_cast<std::uint64_t>(std::floor(ta / p.time_step_us));
  // Background activity: the superposition over pixels is one Poisson process of rate N r,
  // each event on a uniformly drawn pixel.
  const double rate_per_us = ba_rate_hz * static_cast<double>(n_pix) * 1e-6;
  const std::uint32_t noise_label = pack_label(EventSource::kNoise, kNoRotor, -1);
  if (rate_per_us > 0.0) {
    detail::Rng rng(detail::hash_key(key_ba, step_index));
    for (double t = ta + rng.exponential() / rate_per_us; t < tb;
         t += rng.exponential() / rate_per_us) {
      const std::uint64_t r = rng.next();
      // Uniform pixel from the top 32 bits (multiply-high, no modulo bias to speak of).
      const auto pix = static_cast<std::uint32_t>(((r >> 32) * n_pix) >> 32);
      const bool on = rng.uniform() < p.background_activity.on_fraction;
      step_events.push_back({static_cast<std::int64_t>(std::floor(t)),
                             static_cast<std::uint16_t>(pix % width),
                             static_cast<std::uint16_t>(pix / width),
                             static_cast<std::uint8_t>(on ? 1 : 0), noise_label});
    }
  }
  if (rain) {
    rain_events.clear();
    rain->step(ta, tb, rain_events);
    const std::uint32_t rain_label = pack_label(EventSource::kRain, kNoRotor, -1);
    for (const RainEvent& e : rain_events) step_events.push_back({e.t_us, e.x, e.y, e.p, rain_label});
  }
  const std::uint32_t hot_label = pack_label(EventSource::kHotPixel, kNoRotor, -1);
  for (std::size_t h = 0; h < hot.size(); ++h) {
    const double rate = hot[h].second * 1e-6;
    if (!(rate > 0.0)) continue;
    detail::Rng rng(detail::hash_key(key_hot, step_index, h));
    const std::uint32_t pix = hot[h].first;
    for (double t = ta + rng.exponential() / rate; t < tb; t += rng.exponential() / rate) {
      const bool on = (rng.next() >> 63) != 0;
      step_events.push_back({static_cast<std::int64_t>(std::floor(t)),
                             static_cast<std::uint16_t>(pix % width),
                             static_cast<std::uint16_t>(pix / width),
                             static_cast<std::uint8_t>(on ? 1 : 0), hot_label});
    }
  }
}

void EventCameraSimulator::Impl::start(double t_us) {
  // Every pixel settled on what it sees at t (the background; the first step then settles the
  // pixels that see an object without firing).
  snap_a.reset();
  snap_b = snapshots(t_us * 1e-6);
  for (std::uint32_t i = 0; i < n_pix; ++i) {
    const Look look = background_look(i, t_us);
    reset_pixel(px[i], t_us, look.level, look.tau_us);
    px[i].label = pack_label(EventSource::kNoise, kNoRotor, -1);
    credit[i] = Credit{};
  }
  carry.clear();
  buffer.clear();
  buffer_read = 0;
  done_us = t_us;
  first_step = true;
  started = true;
}

void EventCameraSimulator::Impl::run_step(double ta, double tb) {
  ++step_id;
  const double B = tb - ta;
  step_ta = ta;
  step_B = B;
  if (!snap_a || snap_a_t != ta) {
    snap_a = snapshots(ta * 1e-6);
    snap_a_t = ta;
  }
  snap_b = snapshots(tb * 1e-6);
  const SceneSnapshot& A = *snap_a;
  const SceneSnapshot& Bs = snap_b;

  records.clear();
  // Pixels still covered or still firing are visited again (buffers swapped, capacity kept).
  carried.swap(carry);
  carry.clear();
  for (const std::uint32_t pix : carried) touch(pix);

  // Target occlusion for this step.
  occlusion_on = false;
  if (!A.drones.empty() && A.drones.front().target && A.occluder.active) {
    const DroneView& da = A.drones.front();
    const DroneView& db = Bs.drones.front();
    auto frames = [&](const DroneView& d, double z, Frame& f) {
      const Eigen::Matrix3d R = T_EW.linear() * d.state.q_WD.toRotationMatrix();
      f = make_frame(T_EW * (d.state.p_W + d.state.q_WD * Eigen::Vector3d(0, 0, z)), R);
    };
    frames(da, -0.5 * da.size_m.z(), occ_body_a);
    frames(db, -0.5 * db.size_m.z(), occ_body_b);
    frames(da, 0.5 * da.size_m.z(), occ_rotor_a);
    frames(db, 0.5 * db.size_m.z(), occ_rotor_b);
    // n_W . p_W - boundary = (R_EW n_W) . p_E + n_W . t_WE - boundary.
    occ_n_E = (T_EW.linear() * A.occluder.hidden_direction_W).cast<float>();
    const double base = A.occluder.hidden_direction_W.dot(T_WE.translation());
    occ_off_a = static_cast<float>(base - A.occluder.boundary_m);
    occ_off_b = static_cast<float>(base - Bs.occluder.boundary_m);
    occlusion_on = true;
  }

  // Layers.
  const std::size_t nd = std::min(A.drones.size(), Bs.drones.size());
  for (std::size_t i = 0; i < nd; ++i) {
    draw_rotors(A.drones[i], Bs.drones[i], B);
    draw_body(A.drones[i], Bs.drones[i], B);
  }
  auto find_ball = [](const std::vector<BallView>& v, int id) -> const BallView* {
    for (const BallView& b : v) {
      if (b.id == id) return &b;
    }
    return nullptr;
  };
  for (const BallView& ba : A.balls) {
    const BallView* bb = find_ball(Bs.balls, ba.id);
    draw_ball(ba, bb ? *bb : ba, B);
  }
  for (const BallView& bb : Bs.balls) {
    if (!find_ball(A.balls, bb.id)) draw_ball(bb, bb, B);
  }
  // Objects present at one end of the step only (launched, caught, arriving) are drawn where
  // they are at that end.
  auto find_bird = [](const std::vector<BirdView>& v, int id) -> const BirdView* {
    for (const BirdView& b : v) {
      if (b.id == id) return &b;
    }
    return nullptr;
  };
  for (const BirdView& ba : A.birds) {
    const BirdView* bb = find_bird(Bs.birds, ba.id);
    draw_bird(ba, bb ? *bb : ba, B);
  }
  for (const BirdView& bb : Bs.birds) {
    if (!find_bird(A.birds, bb.id)) draw_bird(bb, bb, B);
  }
  for (const LightView& l : Bs.lights) draw_light(l, ta, tb);
  live_shadows.clear();
  for (const ShadowView& s : Bs.shadows) {
    if (s.on_ceiling && s.start_s * 1e6 < tb && s.end_s * 1e6 >= ta) live_shadows.push_back(s);
  }
  for (const ShadowView& s : live_shadows) touch_shadow_changes(s, ta, tb);

  // Pixels.
  step_events.clear();
  const bool init = first_step;
  first_step = false;
  // Records grouped by pixel, in raster order (a counting sort: head[] turns from counts into
  // offsets, then into each pixel's end), so that processing reads them front to back.
  std::int32_t offset = 0;
  for (std::size_t w = 0; w < touched.size(); ++w) {
    for (std::uint64_t word = touched[w]; word; word &= word - 1) {
      const auto pix =
          static_cast<std::uint32_t>(w * 64 + static_cast<unsigned>(std::countr_zero(word)));
      const std::int32_t n = head[pix];
      head[pix] = offset;
      offset += n;
    }
  }
  grouped.resize(records.size());
  for (const Record& r : records) grouped[static_cast<std::size_t>(head[r.pix]++)] = r;
  std::int32_t pos = 0;
  for (std::size_t w = 0; w < touched.size(); ++w) {
    std::uint64_t word = touched[w];
    if (!word) continue;
    touched[w] = 0;
    while (word) {
      const auto pix =
          static_cast<std::uint32_t>(w * 64 + static_cast<unsigned>(std::countr_zero(word)));
      word &= word - 1;
      process_pixel(pix, grouped.data() + pos, head[pix] - pos, ta, tb, init);
      pos = head[pix];
    }
  }
  add_noise(ta, tb);

  // Counting sort by microsecond (stable, so ties keep the deterministic processing order).
  const auto t0 = static_cast<std::int64_t>(std::floor(ta));
  const auto span = static_cast<std::size_t>(static_cast<std::int64_t>(std::ceil(tb)) - t0 + 1);
  bucket.assign(span + 1, 0u);
  for (const StepEvent& e : step_events) ++bucket[static_cast<std::size_t>(e.t_us - t0) + 1];
  for (std::size_t i = 1; i <= span; ++i) bucket[i] += bucket[i - 1];
  sorted_events.resize(step_events.size());
  for (const StepEvent& e : step_events) {
    sorted_events[bucket[static_cast<std::size_t>(e.t_us - t0)]++] = e;
  }
  if (buffer_read > 0 && buffer_read == buffer.size()) {
    buffer.clear();
    buffer_read = 0;
  }
  buffer.insert(buffer.end(), sorted_events.begin(), sorted_events.end());

  snap_a = std::move(snap_b);
  snap_a_t = tb;
  snap_b = *snap_a;  // shadows and lights stay queryable between steps
  done_us = tb;
}

// ---------------------------------------------------------------------------------------------

EventCameraSimulator::EventCameraSimulator(const scenario::World& world,
                                           const geometry::Calibration& calibration,
                                           SimParams params, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(world_snapshots(world), world.scene(), calibration,
                                   std::move(params), seed)) {}

EventCameraSimulator::EventCameraSimulator(SnapshotFunction snapshots, scenario::Scene scene,
                                           const geometry::Calibration& calibration,
                                           SimParams params, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(std::move(snapshots), std::move(scene), calibration,
                                   std::move(params), seed)) {}

EventCameraSimulator::~EventCameraSimulator() = default;

void EventCameraSimulator::simulate(std::int64_t t_begin_us, std::int64_t t_end_us,
                                    std::vector<Event>& events, std::vector<EventLabel>& labels) {
  if (t_begin_us < 0 || t_end_us < t_begin_us) {
    throw std::invalid_argument("EventCameraSimulator::simulate: need 0 <= t_begin <= t_end, got " +
                                std::to_string(t_begin_us) + ", " + std::to_string(t_end_us));
  }
  Impl& m = *impl_;
  if (!m.started || t_begin_us != m.expected_begin_us) m.start(static_cast<double>(t_begin_us));
  m.expected_begin_us = t_end_us;
  const double step = static_cast<double>(m.p.time_step_us);
  while (m.done_us < static_cast<double>(t_end_us)) {
    // Steps sit on the grid k * time_step from scenario time 0 (the first may be shorter).
    const double next = (std::floor(m.done_us / step) + 1.0) * step;
    m.run_step(m.done_us, next);
  }
  events.clear();
  labels.clear();
  std::size_t i = m.buffer_read;
  while (i < m.buffer.size() && m.buffer[i].t_us < t_end_us) {
    const StepEvent& e = m.buffer[i++];
    if (e.t_us < t_begin_us) continue;
    events.push_back({e.t_us, e.x, e.y, e.p});
    labels.push_back(unpack_label(e.label));
  }
  m.buffer_read = i;
  if (m.buffer_read == m.buffer.size()) {
    m.buffer.clear();
    m.buffer_read = 0;
  } else if (m.buffer_read > (1u << 20)) {
    m.buffer.erase(m.buffer.begin(), m.buffer.begin() + static_cast<std::ptrdiff_t>(m.buffer_read));
    m.buffer_read = 0;
  }
}

void EventCameraSimulator::reset() { impl_->started = false; }

Geometry EventCameraSimulator::geometry() const {
  return {static_cast<std::uint32_t>(impl_->width), static_cast<std::uint32_t>(impl_->height)};
}
const SimParams& EventCameraSimulator::params() const { return impl_->p; }
std::uint64_t EventCameraSimulator::seed() const { return impl_->seed; }

double EventCameraSimulator::background_lux(int x, int y) const {
  return impl_->bg_lux.at(static_cast<std::size_t>(y) * impl_->width + x);
}
double EventCameraSimulator::underside_lux(double reflectance) const {
  return impl_->underside_of(reflectance);
}
double EventCameraSimulator::cutoff_hz(double lux) const { return impl_->cutoff_of(lux); }
double EventCameraSimulator::background_activity_hz() const { return impl_->ba_rate_hz; }
PixelThresholds EventCameraSimulator::thresholds(int x, int y) const {
  return impl_->thr.at(static_cast<std::size_t>(y) * impl_->width + x);
}
const std::vector<std::pair<std::uint32_t, double>>& EventCameraSimulator::hot_pixels() const {
  return impl_->hot;
}

std::string_view to_string(EventSource source) {
  switch (source) {
    case EventSource::kNoise:
      return "noise";
    case EventSource::kHotPixel:
      return "hot_pixel";
    case EventSource::kDroneBody:
      return "drone_body";
    case EventSource::kPropeller:
      return "propeller";
    case EventSource::kDistractor:
      return "distractor";
    case EventSource::kOtherDrone:
      return "other_drone";
    case EventSource::kRain:
      return "rain";
  }
  return "?";
}

}  // namespace mmeloc::event_driver::sim
