#include "mmeloc/radar_driver/sim_radar.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "mmeloc/scenario/random.hpp"
#include "mmeloc/scenario/time.hpp"
#include "mmeloc/scenario/world.hpp"
#include "sim_synth.hpp"

namespace mmeloc::radar_driver {

namespace {

using cd = std::complex<double>;
using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kGravity = 9.80665;  // [m/s^2]

double db_to_power(double db) { return std::pow(10.0, db / 10.0); }
double db_to_amplitude(double db) { return std::pow(10.0, db / 20.0); }

// A uniform number in [0, 1) that depends only on (seed, purpose, a, b, c): fixed scattering
// phases per part, independent of how many parts there are or in which order they are visited.
double hash_unit(std::uint64_t seed, std::string_view purpose, int a, int b = 0, int c = 0) {
  std::uint64_t h = scenario::mix_seed(seed, scenario::salt_of(purpose));
  for (const int v : {a, b, c}) h = scenario::mix_seed(h, static_cast<std::uint64_t>(v) + 0x51ULL);
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

// How a scatterer moves within one frame: constant acceleration, plus a sinusoidal vibration
// along a direction, plus rotation on a circle (a blade point about its hub).
struct Motion {
  double t_ref_s = 0.0;  // [s] scenario time the state below refers to
  Vector3d p_W = Vector3d::Zero();
  Vector3d v_W = Vector3d::Zero();
  Vector3d a_W = Vector3d::Zero();
  Vector3d vib_n_W = Vector3d::Zero();  // unit
  double vib_amp_m = 0.0, vib_w = 0.0, vib_phase = 0.0;
  Matrix3d R_WD = Matrix3d::Identity();
  double rot_radius_m = 0.0, az0 = 0.0, az_rate = 0.0;  // [m], [rad], [rad/s] about z_D

  void at(double t_s, Vector3d& p, Vector3d& v) const {
    const double dt = t_s - t_ref_s;
    p = p_W + v_W * dt + 0.5 * a_W * dt * dt;
    v = v_W + a_W * dt;
    if (vib_amp_m != 0.0) {
      const double ph = vib_w * dt + vib_phase;
      p += vib_n_W * (vib_amp_m * std::sin(ph));
      v += vib_n_W * (vib_amp_m * vib_w * std::cos(ph));
    }
    if (rot_radius_m != 0.0) {
      const double az = az0 + az_rate * dt;
      const double c = std::cos(az), s = std::sin(az);
      p += R_WD * Vector3d(rot_radius_m * c, rot_radius_m * s, 0.0);
      v += R_WD * Vector3d(-rot_radius_m * az_rate * s, rot_radius_m * az_rate * c, 0.0);
    }
  }
};

// A reflecting rectangle of the scene (Plane or the ceiling mesh) for multipath.
struct Mirror {
  Vector3d q_W, n_W, u_W, w_W;  // point, unit normal (into the room), in-plane axes
  Vector2d half_m;              // [m] half-extents along u, w (inf: unbounded)
  double gamma = 0.0;           // amplitude reflection coefficient of one bounce, losses included
  int index = 0;                // ScattererTruth::part of its ghosts

  Vector3d reflect_point(const Vector3d& p) const { return p - 2.0 * (p - q_W).dot(n_W) * n_W; }
  Vector3d reflect_dir(const Vector3d& v) const { return v - 2.0 * v.dot(n_W) * n_W; }
  bool contains(const Vector3d& s) const {
    const Vector3d d = s - q_W;
    return std::abs(d.dot(u_W)) <= half_m.x() && std::abs(d.dot(w_W)) <= half_m.y();
  }
  // Where the segment a -> b crosses the plane, if it does.
  std::optional<Vector3d> crossing(const Vector3d& a, const Vector3d& b) const {
    const double da = (a - q_W).dot(n_W), db = (b - q_W).dot(n_W);
    if (da * db >= 0.0) return std::nullopt;
    return a + (b - a) * (da / (da - db));
  }
};

enum class Path {
  kDirect,  // radar -> scatterer -> radar
  kSingle,  // radar -> scatterer -> plane -> radar, and the reverse (same length, summed)
  kDouble,  // radar -> plane -> scatterer -> plane -> radar
};

// One moving scatterer of the frame.
struct Dynamic {
  Motion motion;
  Path path = Path::kDirect;
  int mirror = -1;
  double rcs_m2 = 0.0;
  double gain = 1.0;       // amplitude factor beyond the radar equation (bounces)
  double phase0 = 0.0;     // [rad] fixed scattering phase
  double amplitude = 0.0;  // [counts] set from the geometry at mid-frame
  // Mid-frame points the first leg goes to and the last leg comes from (radar frame): the
  // scatterer, or its image through the mirror.
  Vector3d q_tx_R = Vector3d::UnitZ(), q_rx_R = Vector3d::UnitZ();
  ScattererTruth truth;
};

// A body scattering centre in D.
struct Centre {
  Vector3d c_D;
  Vector3d n_D;  // unit outward normal
  double base = 0.0;
};

// Centres of a multirotor: the belly, the nose (gimbal) and tail, and one per rotor hub (the
// motor housing under it). Weights sum to one.
std::vector<Centre> body_centres(const scenario::DroneModel& m) {
  const double L = m.size_m.x(), H = m.size_m.z();
  std::vector<Centre> c;
  c.push_back({Vector3d(0.0, 0.0, -0.5 * H), -Vector3d::UnitZ(), 0.30});
  c.push_back({Vector3d(0.35 * L, 0.0, -0.5 * H), Vector3d(0.5, 0.0, -1.0).normalized(), 0.15});
  c.push_back({Vector3d(-0.35 * L, 0.0, -0.5 * H), Vector3d(-0.5, 0.0, -1.0).normalized(), 0.15});
  const double per_hub = m.rotors.empty() ? 0.0 : 0.40 / static_cast<double>(m.rotors.size());
  for (const scenario::Rotor& r : m.rotors) {
    c.push_back({Vector3d(r.p_in_D.x(), r.p_in_D.y(), 0.0), -Vector3d::UnitZ(), per_hub});
  }
  double sum = 0.0;
  for (const Centre& x : c) sum += x.base;
  for (Centre& x : c) x.base /= sum;
  return c;
}

}  // namespace

struct RadarSimulator::Impl {
  const scenario::World* world = nullptr;
  geometry::Calibration calib;
  ChirpConfig chirp;
  SimParams params;
  std::uint64_t seed = 0;
  Eigen::Isometry3d T_WR = Eigen::Isometry3d::Identity(), T_RW = Eigen::Isometry3d::Identity();
  Vector3d r_W = Vector3d::Zero();  // radar origin in W

  // Chirp figures.
  int L = 0, n_slots = 0, n_rx = 0, V = 0, N = 0, C = 0, blocks = 0, stride = 0;
  double fs = 0, K = 0, f_first = 0, f_mid = 0, T_chirp = 0, t_first_sample = 0, max_range = 0;
  double k_mid = 0;              // [rad/m] 2 pi f_mid / c
  std::vector<Vector3d> p_tx_R;  // [slot] element position [m]
  std::vector<Vector3d> p_rx_R;  // [rx]
  double A_ref = 0.0;            // [counts]
  double noise_sigma = 0.0;      // [counts] per I or Q

  std::vector<Mirror> mirrors;
  struct DroneShape {
    std::vector<Centre> centres;
  };
  std::vector<DroneShape> shapes;             // [0] target, [1 + k] other drone k
  std::vector<std::vector<double>> drift_db;  // [drone][centre]
  bool have_last = false;
  double last_t0 = 0.0;
  std::mt19937_64 drift_rng;
  sim_detail::NoiseRng noise{0};

  std::vector<Dynamic> clutter_moving;  // vibrating reflectors (placed once)
  std::vector<ScattererTruth> static_truth;
  std::vector<std::complex<float>> static_rows;        // [V][N], identical in every loop
  std::vector<std::complex<float>> static_deriv_rows;  // [V][N] d/d(delta) [counts / m]
  struct Tone {
    double amplitude_m, w, phase;
  };
  std::vector<Tone> platform_tones;
  double platform_delta(double t_s) const {
    double d = 0.0;
    for (const Tone& k : platform_tones) d += k.amplitude_m * std::sin(k.w * t_s + k.phase);
    return d;
  }
  std::vector<SimPointTarget> targets;

  std::vector<Dynamic> dyn;
  std::vector<float> lane_re, lane_im, step_re, step_im, ant_re, ant_im, acc_re, acc_im;
  std::vector<float> noise_buf;                 // [2 N] one row's I and Q noise
  std::vector<std::complex<float>> static_now;  // [N] one row's static part this chirp
  std::vector<float> platform_delta_c;          // [C] [m] platform displacement per chirp
  SimFrameStats stats;

  void setup();
  void place_clutter();
  void add_static(const Vector3d& p_W, double rcs_m2, double phase0, const ScattererTruth& t);
  double pattern(const Vector3d& u_R) const;
  double amplitude(double rcs, double r_tx, double r_rx) const {
    return A_ref * std::sqrt(rcs / params.radar.reference_rcs_m2) *
           (params.radar.reference_range_m * params.radar.reference_range_m) / (r_tx * r_rx);
  }
  double matched_snr_db(double a) const {
    return 10.0 * std::log10(std::max(a * a * N * L / params.radar.noise_power_counts2, 1e-30));
  }
  // Path length [m] and its rate [m/s] of `d` at scenario time t.
  void path(const Dynamic& d, double t, double& len, double& rate) const;
  void mid_frame(Dynamic& d, double t_mid) const;
  void add_drone(const scenario::DroneState& st, const scenario::DroneModel& model, int shape,
                 bool target, double t_mid);
  void add_ghosts(const Dynamic& direct, double t_mid);
  void synthesize(std::int64_t frame_start_ns, RadarCube& cube, std::vector<ScattererTruth>& out);
};

// One-way power pattern: cos^q of the angle off boresight, floored in the front half-space, zero
// behind the antenna plane.
double RadarSimulator::Impl::pattern(const Vector3d& u_R) const {
  const double c = u_R.z();
  if (c <= 0.0) return 0.0;
  return std::max(std::pow(c, params.radar.element_pattern_exponent),
                  db_to_power(params.radar.pattern_floor_db));
}

void RadarSimulator::Impl::setup() {
  T_WR = calib.T_WE * calib.T_ER;
  T_RW = T_WR.inverse();
  r_W = T_WR.translation();

  L = chirp.num_loops;
  n_slots = chirp.chirps_per_loop();
  const std::vector<int> rx = chirp.rx_channels();
  n_rx = static_cast<int>(rx.size());
  V = n_slots * n_rx;
  N = chirp.num_adc_samples;
  C = L * n_slots;
  if (n_rx < 1 || n_rx > sim_detail::kRowsPerChirp || N < 1 || L < 1 || n_slots < 1) {
    throw std::invalid_argument("radar simulator: unsupported chirp configuration");
  }
  if (!chirp.complex_adc) {
    throw std::invalid_argument("radar simulator: only complex ADC sampling is synthesised");
  }
  blocks = (N + sim_detail::kLanes - 1) / sim_detail::kLanes;
  stride = blocks * sim_detail::kLanes;
  fs = chirp.sample_rate_hz;
  K = chirp.slope_hz_per_s;
  f_first = chirp.start_frequency_hz + K * chirp.adc_start_time_s;
  f_mid = f_first + K * 0.5 * (N - 1) / fs;
  k_mid = kTwoPi * f_mid / kSpeedOfLight;
  T_chirp = chirp.chirp_period_s();
  t_first_sample = chirp.idle_time_s + chirp.adc_start_time_s;
  max_range = chirp.max_range_m();

  const auto& ant = calib.radar;
  const double half_lambda = kSpeedOfLight / ant.design_frequency_hz / 2.0;
  for (int s = 0; s < n_slots; ++s) {
    const int t = chirp.tx_order[static_cast<std::size_t>(s)];
    if (t < 0 || t >= static_cast<int>(ant.tx.size())) {
      throw std::invalid_argument("radar simulator: chirp slot " + std::to_string(s) + " uses TX" +
                                  std::to_string(t + 1) + ", which the antenna geometry lacks");
    }
    const auto& e = ant.tx[static_cast<std::size_t>(t)];
    p_tx_R.emplace_back(e.x_half_lambda * half_lambda, e.y_half_lambda * half_lambda, 0.0);
  }
  for (const int r : rx) {
    if (r >= static_cast<int>(ant.rx.size())) {
      throw std::invalid_argument("radar simulator: RX" + std::to_string(r + 1) +
                                  " is enabled, but the antenna geometry lacks it");
    }
    const auto& e = ant.rx[static_cast<std::size_t>(r)];
    p_rx_R.emplace_back(e.x_half_lambda * half_lambda, e.y_half_lambda * half_lambda, 0.0);
  }

  // Reference amplitude: the matched-filter SNR over one antenna's N samples and L loops is
  // N L A^2 / noise_power.
  const auto& re = params.radar;
  A_ref = std::sqrt(re.noise_power_counts2 * db_to_power(re.reference_snr_db) / (N * L));
  noise_sigma = std::sqrt(re.noise_power_counts2 / 2.0);

  // Mirrors: every plane of the scene and the ceiling mesh. The ceiling and anything above the
  // mesh are reached through it twice per bounce (amplitude 1 - rho_mesh).
  const scenario::Scene& scene = world->scene();
  const double loss = db_to_amplitude(-params.multipath.bounce_loss_db);
  const double mesh_rho = scene.ceiling_mesh ? scene.ceiling_mesh->radar_reflectivity : 0.0;
  for (std::size_t i = 0; i < scene.planes.size(); ++i) {
    const scenario::Plane& p = scene.planes[i];
    Mirror m;
    m.q_W = p.point_W;
    m.n_W = p.normal_W.normalized();
    m.u_W = p.u_W.normalized();
    m.w_W = m.n_W.cross(m.u_W);
    m.half_m = p.half_extent_m;
    m.gamma = std::sqrt(p.radar_reflectivity) * loss;
    if (scene.ceiling_mesh && p.point_W.z() > scene.ceiling_mesh->height_m) {
      m.gamma *= 1.0 - mesh_rho;
    }
    m.index = static_cast<int>(i);
    mirrors.push_back(m);
  }
  if (scene.ceiling_mesh) {
    Mirror m;
    m.q_W = Vector3d(0.0, 0.0, scene.ceiling_mesh->height_m);
    m.n_W = -Vector3d::UnitZ();
    m.u_W = Vector3d::UnitX();
    m.w_W = m.n_W.cross(m.u_W);
    m.half_m = scene.ceiling_mesh->half_extent_m;
    m.gamma = std::sqrt(mesh_rho) * loss;
    m.index = -1;
    mirrors.push_back(m);
  }

  shapes.push_back({body_centres(world->drone_model())});
  for (const auto& m : world->other_drone_models()) shapes.push_back({body_centres(m)});
  drift_db.resize(shapes.size());
  for (std::size_t i = 0; i < shapes.size(); ++i) drift_db[i].assign(shapes[i].centres.size(), 0);
  drift_rng = scenario::make_rng(seed, "radar.drift");
  noise = sim_detail::NoiseRng(scenario::mix_seed(seed, scenario::salt_of("radar.noise")));

  static_rows.assign(static_cast<std::size_t>(V) * N, {});
  static_deriv_rows.assign(static_rows.size(), {});
  if (params.platform.vibration_rms_m > 0.0) {
    std::mt19937_64 rng = scenario::make_rng(seed, "radar.platform");
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    const auto& pp = params.platform;
    const double a = pp.vibration_rms_m * std::sqrt(2.0 / pp.vibration_tones);
    for (int k = 0; k < pp.vibration_tones; ++k) {
      const double f = pp.vibration_frequency_hz[0] +
                       uni(rng) * (pp.vibration_frequency_hz[1] - pp.vibration_frequency_hz[0]);
      platform_tones.push_back({a, kTwoPi * f, kTwoPi * uni(rng)});
    }
  }
  if (params.enable.clutter) place_clutter();
  if (params.enable.distractors) {
    // Lights are fixed in the scene: static scatterers under their distractor id.
    for (const auto& d : world->distractors(0.0)) {
      if (d.kind != scenario::DistractorKind::kBlinkingLight) continue;
      ScattererTruth t;
      t.kind = PointLabelKind::kDistractor;
      t.object_id = d.id;
      add_static(d.p_W, d.rcs_m2, kTwoPi * hash_unit(seed, "radar.light", d.id), t);
    }
  }
}

// A static reflector: truth, and its (loop-independent) rows summed into static_rows.
void RadarSimulator::Impl::add_static(const Vector3d& p_W, double rcs_m2, double phase0,
                                      const ScattererTruth& proto) {
  const Vector3d p_R = T_RW * p_W;
  const double R = p_R.norm();
  if (!(R > 1e-3) || R >= max_range) return;
  const Vector3d u = p_R / R;
  const double g = pattern(u);
  const double A = amplitude(rcs_m2, R, R) * g;
  if (!(A > 0.0)) return;
  ScattererTruth t = proto;
  t.p_R = p_R;
  t.direction_R = u;
  t.p_W = p_W;
  t.range_m = R;
  t.radial_velocity_mps = 0.0;
  t.rcs_m2 = rcs_m2;
  t.amplitude = A;
  t.effective_amplitude = 0.0;
  t.expected_snr_db = matched_snr_db(A);
  t.is_static = true;
  static_truth.push_back(t);

  const double tau = 2.0 * R / kSpeedOfLight;
  const double cycles = f_first * tau - 0.5 * K * tau * tau;
  const cd coef = std::polar(A, kTwoPi * (cycles - std::floor(cycles)) + phase0);
  const cd step = std::polar(1.0, kTwoPi * K * tau / fs);
  for (int s = 0; s < n_slots; ++s) {
    for (int r = 0; r < n_rx; ++r) {
      const double ap = k_mid * ((p_R - p_tx_R[static_cast<std::size_t>(s)]).norm() +
                                 (p_R - p_rx_R[static_cast<std::size_t>(r)]).norm() - 2.0 * R);
      cd x = coef * std::polar(1.0, ap);
      // The platform moving by delta along z_R changes this path by -2 delta u_z: phase
      // -2 k delta u_z, to first order a term (-j 2 k u_z) x delta.
      const cd dx = cd(0.0, -2.0 * k_mid * u.z());
      const std::size_t row0 = static_cast<std::size_t>(s * n_rx + r) * N;
      std::complex<float>* row = static_rows.data() + row0;
      std::complex<float>* drow = static_deriv_rows.data() + row0;
      for (int n = 0; n < N; ++n, x *= step) {
        row[n] += std::complex<float>(x);
        drow[n] += std::complex<float>(dx * x);
      }
    }
  }
}

void RadarSimulator::Impl::place_clutter() {
  const scenario::Scene& scene = world->scene();
  const SimClutterParams& cp = params.clutter;
  std::mt19937_64 rng = scenario::make_rng(seed, "radar.clutter");
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double sin_fov = std::sin(cp.fov_half_angle_deg * std::numbers::pi / 180.0);
  const double r_min = 0.3, r_max = 0.98 * max_range;
  const Matrix3d R_WR = T_WR.rotation();
  auto draw_direction_W = [&]() {
    double ux, uy;
    do {
      ux = (2.0 * uni(rng) - 1.0) * sin_fov;
      uy = (2.0 * uni(rng) - 1.0) * sin_fov;
    } while (ux * ux + uy * uy > sin_fov * sin_fov);
    return Vector3d(R_WR * Vector3d(ux, uy, std::sqrt(1.0 - ux * ux - uy * uy)));
  };
  const std::optional<Mirror> mesh = [&]() -> std::optional<Mirror> {
    for (const Mirror& m : mirrors) {
      if (m.index == -1) return m;
    }
    return std::nullopt;
  }();
  const double mesh_rho = scene.ceiling_mesh ? scene.ceiling_mesh->radar_reflectivity : 0.0;
  int index = 0;
  // One reflector: static ones go into the precomputed part, vibrating ones are synthesised per
  // frame (what clutter removal leaves of them is the clutter the chain reports).
  struct Vibration {
    double fraction;
    std::array<double, 2> amplitude_m, frequency_hz;
  };
  const Vibration surface_vib{cp.surface_vibrating_fraction, cp.surface_vibration_amplitude_m,
                              cp.surface_vibration_frequency_hz};
  const Vibration mesh_vib{cp.mesh_flutter_fraction, cp.mesh_flutter_amplitude_m,
                           cp.mesh_flutter_frequency_hz};
  const Vibration none{0.0, {0.0, 0.0}, {0.0, 0.0}};
  auto add = [&](const Vector3d& p_W, const Vector3d& n_W, double median_rcs_m2, int part,
                 const Vibration& vib) {
    double rcs = median_rcs_m2 * db_to_power(cp.rcs_spread_db * gauss(rng));
    if (mesh && part != -1 && mesh->crossing(r_W, p_W) &&
        mesh->contains(*mesh->crossing(r_W, p_W))) {
      rcs *= (1.0 - mesh_rho) * (1.0 - mesh_rho);  // through the net and back
    }
    const double phase0 = kTwoPi * uni(rng);
    const bool vibrates = uni(rng) < vib.fraction;
    const double amp = vib.amplitude_m[0] + uni(rng) * (vib.amplitude_m[1] - vib.amplitude_m[0]);
    const double freq =
        vib.frequency_hz[0] + uni(rng) * (vib.frequency_hz[1] - vib.frequency_hz[0]);
    const double vib_phase = kTwoPi * uni(rng);
    ScattererTruth t;
    t.kind = PointLabelKind::kClutter;
    t.object_id = index++;
    t.part = part;
    if (!(rcs > 0.0)) return;
    if (!vibrates || amp <= 0.0 || freq <= 0.0) {
      add_static(p_W, rcs, phase0, t);
      return;
    }
    Dynamic d;
    d.motion.t_ref_s = 0.0;  // the vibration runs on scenario time
    d.motion.p_W = p_W;
    d.motion.vib_n_W = n_W.normalized();
    d.motion.vib_amp_m = amp;
    d.motion.vib_w = kTwoPi * freq;
    d.motion.vib_phase = vib_phase;
    d.rcs_m2 = rcs;
    d.phase0 = phase0;
    d.truth = t;
    clutter_moving.push_back(d);
  };

  // Opaque surfaces: the first plane or box each ray hits.
  for (int i = 0; i < cp.surface_reflectors; ++i) {
    const Vector3d d = draw_direction_W();
    double best = std::numeric_limits<double>::infinity();
    int part = 0;
    double refl = 0.0;
    Vector3d normal = Vector3d::UnitZ();
    for (std::size_t k = 0; k < scene.planes.size(); ++k) {
      const scenario::Plane& p = scene.planes[k];
      const Vector3d n = p.normal_W.normalized();
      const double den = d.dot(n);
      if (den >= 0.0) continue;  // seen from behind or edge-on
      const double t = (p.point_W - r_W).dot(n) / den;
      if (!(t > 1e-6) || t >= best) continue;
      const Vector3d s = r_W + t * d - p.point_W;
      const Vector3d u = p.u_W.normalized();
      if (std::abs(s.dot(u)) > p.half_extent_m.x() ||
          std::abs(s.dot(n.cross(u))) > p.half_extent_m.y()) {
        continue;
      }
      best = t;
      part = static_cast<int>(k);
      refl = p.radar_reflectivity;
      normal = n;
    }
    for (std::size_t k = 0; k < scene.boxes.size(); ++k) {
      // Slab test in the box's own (yawed) frame.
      const scenario::Box& b = scene.boxes[k];
      const Eigen::AngleAxisd yaw(-b.yaw_rad, Vector3d::UnitZ());
      const Vector3d o = yaw * (r_W - b.center_W), dir = yaw * d;
      double t0 = -std::numeric_limits<double>::infinity(), t1 = -t0;
      int axis = -1;
      double sign = 1.0;
      bool miss = false;
      for (int a = 0; a < 3 && !miss; ++a) {
        const double h = 0.5 * b.size_m[a];
        if (std::abs(dir[a]) < 1e-12) {
          miss = std::abs(o[a]) > h;
          continue;
        }
        double ta = (-h - o[a]) / dir[a], tb = (h - o[a]) / dir[a];
        double sa = -1.0;
        if (ta > tb) {
          std::swap(ta, tb);
          sa = 1.0;
        }
        if (ta > t0) {
          t0 = ta;
          axis = a;
          sign = sa;
        }
        t1 = std::min(t1, tb);
        miss = t0 > t1;
      }
      if (miss || axis < 0 || !(t0 > 1e-6) || t0 >= best) continue;
      Vector3d n_box = Vector3d::Zero();
      n_box[axis] = sign;
      best = t0;
      part = -2 - static_cast<int>(k);
      refl = b.radar_reflectivity;
      normal = yaw.inverse() * n_box;
    }
    if (!(best >= r_min && best <= r_max)) continue;  // sky, or beyond the IF band
    add(r_W + best * d, normal, cp.reflector_rcs_m2 * refl, part, surface_vib);
  }

  if (mesh) {
    for (int i = 0; i < cp.mesh_reflectors; ++i) {
      const Vector3d d = draw_direction_W();
      const double den = d.dot(mesh->n_W);
      if (den >= 0.0) continue;
      const double t = (mesh->q_W - r_W).dot(mesh->n_W) / den;
      const Vector3d s = r_W + t * d;
      if (!(t >= r_min && t <= r_max) || !mesh->contains(s)) continue;
      add(s, mesh->n_W, cp.reflector_rcs_m2 * mesh_rho, -1, mesh_vib);
    }
  }

  // Fixtures hanging under the ceiling (static: what makes them visible is the platform's
  // vibration).
  if (const scenario::Plane* ceiling = scene.find_plane("ceiling")) {
    const Vector3d n = ceiling->normal_W.normalized();
    const int part = static_cast<int>(ceiling - scene.planes.data());
    for (int i = 0; i < cp.ceiling_fixtures; ++i) {
      const Vector3d d = draw_direction_W();
      const double den = d.dot(n);
      if (den >= 0.0) continue;
      const Vector3d q = ceiling->point_W + cp.fixture_drop_m * n;
      const double t = (q - r_W).dot(n) / den;
      const Vector3d s = r_W + t * d;
      const Vector3d off = s - ceiling->point_W;
      const Vector3d u = ceiling->u_W.normalized();
      if (!(t >= r_min && t <= r_max) || std::abs(off.dot(u)) > ceiling->half_extent_m.x() ||
          std::abs(off.dot(n.cross(u))) > ceiling->half_extent_m.y()) {
        continue;
      }
      add(s, d, cp.fixture_rcs_m2, part, none);
    }
  }

  // The specular image of the radar in each plane it faces (the flat ceiling and the net
  // overhead): a mirror at distance d returns what a point of RCS pi d^2 Gamma^2 at its foot
  // would. Gamma includes the bounce loss and, for the ceiling, the two passes through the net.
  if (cp.plane_speculars) {
    for (const Mirror& m : mirrors) {
      const double dist = (r_W - m.q_W).dot(m.n_W);
      const Vector3d foot = r_W - dist * m.n_W;
      if (!(dist >= r_min && dist <= r_max) || !m.contains(foot)) continue;
      ScattererTruth t;
      t.kind = PointLabelKind::kClutter;
      t.object_id = index++;
      t.part = m.index;
      add_static(foot, std::numbers::pi * dist * dist * m.gamma * m.gamma, std::numbers::pi, t);
    }
  }
}

void RadarSimulator::Impl::path(const Dynamic& d, double t, double& len, double& rate) const {
  Vector3d p, v;
  d.motion.at(t, p, v);
  if (d.path == Path::kDirect) {
    const Vector3d e = p - r_W;
    const double R = e.norm();
    len = 2.0 * R;
    rate = 2.0 * e.dot(v) / R;
    return;
  }
  const Mirror& m = mirrors[static_cast<std::size_t>(d.mirror)];
  const Vector3d e2 = m.reflect_point(p) - r_W;
  const double R2 = e2.norm();
  const double rate2 = e2.dot(m.reflect_dir(v)) / R2;
  if (d.path == Path::kDouble) {
    len = 2.0 * R2;
    rate = 2.0 * rate2;
    return;
  }
  const Vector3d e = p - r_W;
  const double R = e.norm();
  len = R + R2;
  rate = e.dot(v) / R + rate2;
}

// Directions, amplitude and the apparent truth at the middle of the frame.
void RadarSimulator::Impl::mid_frame(Dynamic& d, double t_mid) const {
  Vector3d p, v;
  d.motion.at(t_mid, p, v);
  const Matrix3d R_RW = T_RW.rotation();
  const Vector3d e = p - r_W;
  const double R = e.norm();
  const Vector3d u = R_RW * (e / R);
  double r_tx = R, r_rx = R, gain = d.gain;
  Vector3d u_app = u;
  double range = R, vr = e.dot(v) / R;
  if (d.path == Path::kDirect) {
    d.q_tx_R = d.q_rx_R = T_RW * p;
    gain *= pattern(u);
  } else {
    const Mirror& m = mirrors[static_cast<std::size_t>(d.mirror)];
    const Vector3d e2 = m.reflect_point(p) - r_W;
    const double R2 = e2.norm();
    const Vector3d u2 = R_RW * (e2 / R2);
    const double vr2 = e2.dot(m.reflect_dir(v)) / R2;
    const Vector3d image_R = T_RW * m.reflect_point(p);
    d.q_tx_R = d.path == Path::kDouble ? image_R : Vector3d(T_RW * p);
    d.q_rx_R = image_R;
    if (d.path == Path::kDouble) {
      r_tx = r_rx = R2;
      gain *= pattern(u2);
      u_app = u2;
      range = R2;
      vr = vr2;
    } else {
      r_rx = R2;
      gain *= std::sqrt(pattern(u) * pattern(u2));
      u_app = (u + u2).normalized();
      range = 0.5 * (R + R2);
      vr = 0.5 * (vr + vr2);
    }
  }
  // The IF filter passes beat frequencies up to the sampling rate only: farther paths are gone.
  d.amplitude = range < max_range ? amplitude(d.rcs_m2, r_tx, r_rx) * gain : 0.0;
  ScattererTruth& t = d.truth;
  t.p_W = p;
  t.range_m = range;
  t.radial_velocity_mps = vr;
  t.direction_R = u_app;
  t.p_R = range * u_app;
  t.rcs_m2 = d.rcs_m2;
  t.amplitude = d.amplitude;
  t.is_static = false;
}

// Body centres and blade points of one drone (and their images).
void RadarSimulator::Impl::add_drone(const scenario::DroneState& st,
                                     const scenario::DroneModel& model, int shape, bool target,
                                     double t_mid) {
  const Matrix3d R_WD = st.q_WD.toRotationMatrix();
  const Vector3d omega_W = R_WD * st.omega_D;
  const SimDroneParams& dp = params.drone;
  const bool body = target ? params.enable.drone : params.enable.other_drones;
  const bool blades = target ? params.enable.propellers : params.enable.other_drones;
  const PointLabelKind body_kind = target ? PointLabelKind::kDrone : PointLabelKind::kOtherDrone;
  const PointLabelKind blade_kind =
      target ? PointLabelKind::kPropeller : PointLabelKind::kOtherDrone;
  const double sigma_body = model.rcs_m2 * (1.0 - dp.blade_rcs_fraction);
  auto aspect = [&](const Vector3d& n_W, const Vector3d& p_W) {
    const Vector3d back = (r_W - p_W).normalized();
    return dp.aspect_floor +
           (1.0 - dp.aspect_floor) * std::pow(std::max(0.0, n_W.dot(back)), dp.aspect_exponent);
  };

  std::vector<Dynamic> centres;
  const auto& cs = shapes[static_cast<std::size_t>(shape)].centres;
  for (std::size_t i = 0; i < cs.size() && body; ++i) {
    const Vector3d r = R_WD * cs[i].c_D;
    Dynamic d;
    d.motion.t_ref_s = t_mid;
    d.motion.p_W = st.p_W + r;
    d.motion.v_W = st.v_W + omega_W.cross(r);
    d.motion.a_W = st.a_W;
    const double w = cs[i].base * aspect(R_WD * cs[i].n_D, d.motion.p_W) *
                     db_to_power(drift_db[static_cast<std::size_t>(shape)][i]);
    d.rcs_m2 = sigma_body * w;
    d.phase0 = kTwoPi * hash_unit(seed, "radar.centre", st.id, static_cast<int>(i));
    d.truth.kind = body_kind;
    d.truth.object_id = st.id;
    d.truth.part = static_cast<int>(i);
    mid_frame(d, t_mid);
    centres.push_back(d);
  }
  if (blades && dp.blade_rcs_fraction > 0.0) {
    int part = 0;
    const int n_pts = static_cast<int>(dp.blade_point_radii.size());
    int n_blade_points = 0;
    for (const auto& r : st.rotors) n_blade_points += r.blade_count * n_pts;
    const double sigma_point = model.rcs_m2 * dp.blade_rcs_fraction / std::max(1, n_blade_points);
    for (std::size_t j = 0; j < st.rotors.size(); ++j) {
      const scenario::RotorState& rs = st.rotors[j];
      const double sign = rs.spin == scenario::SpinDirection::kCounterClockwise ? 1.0 : -1.0;
      const Vector3d hub_r = rs.hub_W - st.p_W;
      for (int b = 0; b < rs.blade_count; ++b) {
        for (int k = 0; k < n_pts; ++k, ++part) {
          Dynamic d;
          d.motion.t_ref_s = t_mid;
          d.motion.p_W = rs.hub_W;
          d.motion.v_W = st.v_W + omega_W.cross(hub_r);
          d.motion.a_W = st.a_W;
          d.motion.R_WD = R_WD;
          d.motion.rot_radius_m = dp.blade_point_radii[static_cast<std::size_t>(k)] * rs.radius_m;
          d.motion.az0 = rs.blade_azimuth_D_rad + kTwoPi * b / rs.blade_count;
          d.motion.az_rate = sign * kTwoPi * rs.rev_per_s;
          // Blades face down: their return follows the rotor plane's tilt like the belly's.
          d.rcs_m2 = sigma_point * aspect(-R_WD.col(2), rs.hub_W);
          d.phase0 = kTwoPi * hash_unit(seed, "radar.blade", st.id, static_cast<int>(j), b * 8 + k);
          d.truth.kind = blade_kind;
          d.truth.object_id = st.id;
          d.truth.part = part;
          d.truth.doppler_spread = true;
          mid_frame(d, t_mid);
          dyn.push_back(d);
        }
      }
    }
  }
  // Ghosts of the strongest centres.
  if (params.enable.multipath && params.multipath.enabled && params.multipath.centres > 0) {
    std::vector<const Dynamic*> order;
    for (const Dynamic& d : centres) order.push_back(&d);
    std::sort(order.begin(), order.end(),
              [](const Dynamic* a, const Dynamic* b) { return a->amplitude > b->amplitude; });
    const std::size_t n =
        std::min(order.size(), static_cast<std::size_t>(params.multipath.centres));
    for (std::size_t i = 0; i < n; ++i) add_ghosts(*order[i], t_mid);
  }
  for (Dynamic& d : centres) dyn.push_back(std::move(d));
}

void RadarSimulator::Impl::add_ghosts(const Dynamic& direct, double t_mid) {
  const double floor_amp = direct.amplitude * db_to_amplitude(params.multipath.min_relative_db);
  Vector3d p, v;
  direct.motion.at(t_mid, p, v);
  for (std::size_t k = 0; k < mirrors.size(); ++k) {
    const Mirror& m = mirrors[k];
    // The radar and the object must face the plane's reflecting side, and the specular point
    // (where the line radar -> image crosses the plane) must lie on it.
    if ((r_W - m.q_W).dot(m.n_W) <= 0.0 || (p - m.q_W).dot(m.n_W) <= 0.0) continue;
    const Vector3d image = m.reflect_point(p);
    const auto s = m.crossing(r_W, image);
    if (!s || !m.contains(*s)) continue;
    for (const Path kind : {Path::kSingle, Path::kDouble}) {
      if (kind == Path::kDouble && !params.multipath.double_bounce) continue;
      Dynamic g = direct;
      g.path = kind;
      g.mirror = static_cast<int>(k);
      g.gain = kind == Path::kSingle ? m.gamma : m.gamma * m.gamma;
      // A conducting surface reflects with a phase of pi per bounce.
      g.phase0 = direct.phase0 + (kind == Path::kSingle ? 1.0 : 2.0) * std::numbers::pi;
      g.truth.kind = PointLabelKind::kMultipath;
      g.truth.object_id = direct.truth.object_id;
      g.truth.part = m.index;
      g.truth.doppler_spread = false;
      mid_frame(g, t_mid);
      if (!(g.amplitude >= floor_amp) || !(g.amplitude > 0.0)) continue;
      dyn.push_back(g);
    }
  }
}

void RadarSimulator::Impl::synthesize(std::int64_t frame_start_ns, RadarCube& cube,
                                      std::vector<ScattererTruth>& out) {
  const double t0 = scenario::to_seconds(frame_start_ns);
  const double t_mid = t0 + 0.5 * C * T_chirp;

  // Scattering-centre drift: an Ornstein-Uhlenbeck step over the time since the last frame
  // (exact for any step), from the stationary law on the first frame or after a jump back.
  {
    const SimDroneParams& dp = params.drone;
    std::normal_distribution<double> gauss(0.0, 1.0);
    const bool fresh = !have_last || t0 < last_t0;
    const double a = fresh ? 0.0 : std::exp(-(t0 - last_t0) / dp.drift_time_constant_s);
    const double b = dp.drift_sigma_db * std::sqrt(1.0 - a * a);
    for (auto& v : drift_db) {
      for (double& x : v) x = a * x + b * gauss(drift_rng);
    }
    have_last = true;
    last_t0 = t0;
  }

  dyn.clear();
  add_drone(world->drone(t_mid), world->drone_model(), 0, true, t_mid);
  if (params.enable.other_drones) {
    const auto others = world->other_drones(t_mid);
    for (std::size_t k = 0; k < others.size(); ++k) {
      add_drone(others[k], world->other_drone_models()[k], static_cast<int>(k) + 1, false, t_mid);
    }
  }
  if (params.enable.distractors) {
    for (const auto& ds : world->distractors(t_mid)) {
      using scenario::DistractorKind;
      if (!ds.active) continue;
      if (ds.kind != DistractorKind::kTennisBall && ds.kind != DistractorKind::kFootball &&
          ds.kind != DistractorKind::kBird) {
        continue;  // lights are static, shadows invisible to radar, drones handled above
      }
      Dynamic d;
      d.motion.t_ref_s = t_mid;
      d.motion.p_W = ds.p_W;
      d.motion.v_W = ds.v_W;
      if (ds.kind != DistractorKind::kBird) d.motion.a_W = Vector3d(0.0, 0.0, -kGravity);
      d.truth.kind = PointLabelKind::kDistractor;
      d.truth.object_id = ds.id;
      d.phase0 = kTwoPi * hash_unit(seed, "radar.distractor", ds.id);
      if (ds.kind == DistractorKind::kBird) {
        // Body and two wing points flapping up and down at the wing-beat frequency.
        const auto& bird = std::get<scenario::BirdDetail>(ds.detail);
        d.rcs_m2 = 0.6 * ds.rcs_m2;
        mid_frame(d, t_mid);
        dyn.push_back(d);
        Vector3d side = Vector3d::UnitZ().cross(ds.v_W);
        side = side.norm() > 1e-9 ? side.normalized() : Vector3d::UnitY();
        for (int w = 0; w < 2; ++w) {
          Dynamic wing = d;
          wing.motion.p_W = ds.p_W + (w == 0 ? 0.35 : -0.35) * ds.size_m * side;
          wing.motion.vib_n_W = Vector3d::UnitZ();
          wing.motion.vib_amp_m = 0.15 * ds.size_m;
          wing.motion.vib_w = kTwoPi * bird.wing_beat_hz;
          wing.motion.vib_phase = bird.wing_phase_rad;
          wing.rcs_m2 = 0.2 * ds.rcs_m2;
          wing.phase0 = kTwoPi * hash_unit(seed, "radar.wing", ds.id, w);
          wing.truth.part = 1 + w;
          wing.truth.doppler_spread = true;
          mid_frame(wing, t_mid);
          dyn.push_back(wing);
        }
        continue;
      }
      d.rcs_m2 = ds.rcs_m2;
      mid_frame(d, t_mid);
      dyn.push_back(d);
    }
  }
  for (const SimPointTarget& pt : targets) {
    Dynamic d;
    d.motion.t_ref_s = t0;
    d.motion.p_W = T_WR * pt.p_R;
    d.motion.v_W = T_WR.rotation() * pt.v_R;
    d.rcs_m2 = pt.rcs_m2;
    d.truth.kind = PointLabelKind::kDistractor;
    d.truth.object_id = pt.id;
    mid_frame(d, t_mid);
    dyn.push_back(d);
  }
  for (const Dynamic& c : clutter_moving) {
    Dynamic d = c;
    mid_frame(d, t_mid);
    dyn.push_back(d);
  }

  // The cost is linear in the scatterers: beyond the budget the weakest go.
  stats = {};
  stats.static_scatterers = static_cast<int>(static_truth.size());
  const std::size_t budget = static_cast<std::size_t>(params.max_dynamic_scatterers);
  dyn.erase(
      std::remove_if(dyn.begin(), dyn.end(), [](const Dynamic& d) { return !(d.amplitude > 0.0); }),
      dyn.end());
  if (dyn.size() > budget) {
    std::stable_sort(dyn.begin(), dyn.end(),
                     [](const Dynamic& a, const Dynamic& b) { return a.amplitude > b.amplitude; });
    stats.dropped_scatterers = static_cast<int>(dyn.size() - budget);
    dyn.resize(budget);
  }
  const int S = static_cast<int>(dyn.size());
  stats.dynamic_scatterers = S;
  const int Sp = S + (S % 2);  // the kernel takes scatterers in pairs

  // Per scatterer and chirp: the first eight samples (lanes) and the eighth power of the
  // per-sample phasor; per scatterer, TX slot and receiver: the antenna factor.
  constexpr int kL = sim_detail::kLanes, kR = sim_detail::kRowsPerChirp;
  lane_re.assign(static_cast<std::size_t>(C) * Sp * kL, 0.0f);
  lane_im.assign(lane_re.size(), 0.0f);
  step_re.assign(static_cast<std::size_t>(C) * Sp, 1.0f);
  step_im.assign(step_re.size(), 0.0f);
  ant_re.assign(static_cast<std::size_t>(n_slots) * Sp * kR, 0.0f);
  ant_im.assign(ant_re.size(), 0.0f);
  for (int s = 0; s < S; ++s) {
    Dynamic& d = dyn[static_cast<std::size_t>(s)];
    cd phasor_sum = 0.0;  // over slot-0 chirps: what clutter removal subtracts
    for (int c = 0; c < C; ++c) {
      const double t = t0 + c * T_chirp + t_first_sample;
      double len = 0.0, rate = 0.0;
      path(d, t, len, rate);
      const double tau = len / kSpeedOfLight, tau_rate = rate / kSpeedOfLight;
      const double cycles = f_first * tau - 0.5 * K * tau * tau;
      const double phi = kTwoPi * (cycles - std::floor(cycles)) + d.phase0;
      const double omega = kTwoPi * (K * tau + f_mid * tau_rate) / fs;  // [rad/sample]
      const cd unit = std::polar(1.0, phi);
      if (c % n_slots == 0) phasor_sum += unit;
      // Lanes x w^k, then w^8 by the same products (one sincos per chirp for the tone).
      const cd w = std::polar(1.0, omega);
      cd wk = 1.0;
      const std::size_t base = (static_cast<std::size_t>(c) * Sp + s) * kL;
      for (int k = 0; k < kL; ++k, wk *= w) {
        const cd x = d.amplitude * unit * wk;
        lane_re[base + k] = static_cast<float>(x.real());
        lane_im[base + k] = static_cast<float>(x.imag());
      }
      step_re[static_cast<std::size_t>(c) * Sp + s] = static_cast<float>(wk.real());
      step_im[static_cast<std::size_t>(c) * Sp + s] = static_cast<float>(wk.imag());
    }
    // Antenna factor: the element's extra path on each leg (exact, so the near field's curvature
    // is kept), at the window's centre frequency.
    auto extra = [](const Vector3d& q, const Vector3d& e) { return (q - e).norm() - q.norm(); };
    double ant_power = 0.0;
    for (int q = 0; q < n_slots; ++q) {
      const Vector3d& pt = p_tx_R[static_cast<std::size_t>(q)];
      for (int r = 0; r < n_rx; ++r) {
        const Vector3d& pr = p_rx_R[static_cast<std::size_t>(r)];
        cd a = std::polar(1.0, k_mid * (extra(d.q_tx_R, pt) + extra(d.q_rx_R, pr)));
        if (d.path == Path::kSingle) {
          // The reverse path (out via the plane, back direct) has the same length.
          a += std::polar(1.0, k_mid * (extra(d.q_rx_R, pt) + extra(d.q_tx_R, pr)));
        }
        ant_power += std::norm(a);
        const std::size_t i = (static_cast<std::size_t>(q) * Sp + s) * kR + r;
        ant_re[i] = static_cast<float>(a.real());
        ant_im[i] = static_cast<float>(a.imag());
      }
    }
    ScattererTruth& t = d.truth;
    t.amplitude = d.amplitude * std::sqrt(ant_power / V);
    const double mean = std::abs(phasor_sum) / L;
    t.effective_amplitude = t.amplitude * std::sqrt(std::max(0.0, 1.0 - mean * mean));
    t.expected_snr_db = matched_snr_db(t.effective_amplitude);
  }

  // The platform's displacement at each chirp, and what of it survives clutter removal (its
  // deviation from the mean over the loops, rms): the static reflectors' residual.
  platform_delta_c.resize(static_cast<std::size_t>(C));
  double delta_mean = 0.0, delta_sq = 0.0;
  for (int c = 0; c < C; ++c) {
    const double d = platform_delta(t0 + c * T_chirp + t_first_sample + 0.5 * N / fs);
    platform_delta_c[static_cast<std::size_t>(c)] = static_cast<float>(d);
    if (c % n_slots == 0) {
      delta_mean += d / L;
      delta_sq += d * d / L;
    }
  }
  const double delta_residual = std::sqrt(std::max(0.0, delta_sq - delta_mean * delta_mean));

  // Rows: per chirp the four receivers at once, then the static part and the noise.
  cube.resize({L, V, N});
  cube.stamp_ns = frame_start_ns;
  acc_re.resize(static_cast<std::size_t>(kR) * stride);
  acc_im.resize(acc_re.size());
  const bool with_noise = params.enable.noise && noise_sigma > 0.0;
  noise_buf.resize(2 * static_cast<std::size_t>(N));
  static_now.resize(static_cast<std::size_t>(N));
  for (int c = 0; c < C; ++c) {
    const int m = c / n_slots, q = c % n_slots;
    std::fill(acc_re.begin(), acc_re.end(), 0.0f);
    std::fill(acc_im.begin(), acc_im.end(), 0.0f);
    if (Sp > 0) {
      sim_detail::accumulate_chirp(Sp, blocks,
                                   lane_re.data() + static_cast<std::size_t>(c) * Sp * kL,
                                   lane_im.data() + static_cast<std::size_t>(c) * Sp * kL,
                                   step_re.data() + static_cast<std::size_t>(c) * Sp,
                                   step_im.data() + static_cast<std::size_t>(c) * Sp,
                                   ant_re.data() + static_cast<std::size_t>(q) * Sp * kR,
                                   ant_im.data() + static_cast<std::size_t>(q) * Sp * kR,
                                   acc_re.data(), acc_im.data(), stride);
    }
    const float delta = platform_delta_c[static_cast<std::size_t>(c)];
    for (int r = 0; r < n_rx; ++r) {
      const int v = q * n_rx + r;
      std::complex<float>* dst = &cube.at(m, v, 0);
      const std::complex<float>* st0 = static_rows.data() + static_cast<std::size_t>(v) * N;
      const std::complex<float>* dst0 = static_deriv_rows.data() + static_cast<std::size_t>(v) * N;
      for (int n = 0; n < N; ++n)
        static_now[static_cast<std::size_t>(n)] = st0[n] + delta * dst0[n];
      const std::complex<float>* st = static_now.data();
      const float* ar = acc_re.data() + static_cast<std::size_t>(r) * stride;
      const float* ai = acc_im.data() + static_cast<std::size_t>(r) * stride;
      if (with_noise) {
        const float sg = static_cast<float>(noise_sigma);
        noise.gaussians(noise_buf.data(), 2 * N);
        for (int n = 0; n < N; ++n) {
          dst[n] = st[n] +
                   std::complex<float>(ar[n] + sg * noise_buf[2 * static_cast<std::size_t>(n)],
                                       ai[n] + sg * noise_buf[2 * static_cast<std::size_t>(n) + 1]);
        }
      } else {
        for (int n = 0; n < N; ++n) dst[n] = st[n] + std::complex<float>(ar[n], ai[n]);
      }
    }
  }

  out.clear();
  out.reserve(dyn.size() + static_truth.size());
  for (const Dynamic& d : dyn) out.push_back(d.truth);
  for (const ScattererTruth& st : static_truth) {
    ScattererTruth& t = out.emplace_back(st);
    t.effective_amplitude =
        t.amplitude * 2.0 * k_mid * std::abs(t.direction_R.z()) * delta_residual;
    t.expected_snr_db = matched_snr_db(t.effective_amplitude);
    t.is_static = !(t.effective_amplitude > 0.0);
  }
}

RadarSimulator::RadarSimulator(const scenario::World& world,
                               const geometry::Calibration& calibration, const ChirpConfig& chirp,
                               const SimParams& params, std::uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  impl_->world = &world;
  impl_->calib = calibration;
  impl_->chirp = chirp;
  impl_->params = params;
  impl_->seed = seed;
  impl_->setup();
}

RadarSimulator::~RadarSimulator() = default;
RadarSimulator::RadarSimulator(RadarSimulator&&) noexcept = default;
RadarSimulator& RadarSimulator::operator=(RadarSimulator&&) noexcept = default;

RadarCubeShape RadarSimulator::shape() const { return {impl_->L, impl_->V, impl_->N}; }

void RadarSimulator::synthesize(std::int64_t frame_start_ns, RadarCube& cube,
                                std::vector<ScattererTruth>& truth) {
  impl_->synthesize(frame_start_ns, cube, truth);
}

void RadarSimulator::set_point_targets(std::vector<SimPointTarget> targets) {
  impl_->targets = std::move(targets);
}

double RadarSimulator::amplitude_counts(double rcs_m2, double r_tx_m, double r_rx_m) const {
  return impl_->amplitude(rcs_m2, r_tx_m, r_rx_m) * impl_->pattern(Vector3d::UnitZ());
}

double RadarSimulator::expected_snr_db(double amplitude) const {
  return impl_->matched_snr_db(amplitude);
}

const Eigen::Isometry3d& RadarSimulator::T_WR() const { return impl_->T_WR; }
const std::vector<ScattererTruth>& RadarSimulator::static_scatterers() const {
  return impl_->static_truth;
}
const SimFrameStats& RadarSimulator::last_stats() const { return impl_->stats; }
const SimParams& RadarSimulator::params() const { return impl_->params; }
const ChirpConfig& RadarSimulator::chirp() const { return impl_->chirp; }

}  // namespace mmeloc::radar_driver
