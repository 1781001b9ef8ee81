#include "mmeloc/evaluate/engine.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "mmeloc/evaluate/ekf_fusion.hpp"
#include "mmeloc/evaluate/naive_front_end.hpp"
#include "mmeloc/evaluate/radar_cluster_tracker.hpp"
#include "mmeloc/evaluate/stereo_triangulation.hpp"
#include "mmeloc/geometry/camera.hpp"
#include "mmeloc/optimizer/ceres_window.hpp"
#include "mmeloc/optimizer/gajo.hpp"
#include "mmeloc/optimizer/prediction_timer.hpp"
#include "mmeloc/tracker/cct.hpp"

namespace mmeloc::evaluate {
namespace {

namespace opt = mmeloc::optimizer;

double elapsed_ms(std::chrono::steady_clock::time_point a,
                  std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

bool has_position(opt::Status s) {
  return s != opt::Status::Initialising && s != opt::Status::Lost;
}

// One method's running state: what it produced and what it cost.
struct Output {
  std::int64_t stamp_ns;
  Eigen::Vector3d p_W;
};
struct MethodState {
  std::string name;
  std::vector<Output> positions;  // outputs with a position, production order
  std::size_t outputs = 0, predictions = 0;
  std::vector<double> latencies_ms;
  double busy_ms = 0.0;  // method's own processing time (CCT's is added at the end)
};

// A GAJO-based method with the optimizer node's prediction timer on sensor time.
struct GajoMethod {
  GajoMethod(const opt::Params& p, const geometry::Calibration& c, bool ceres)
      : gajo(p, c), timer(p.output), batch(ceres), T_WE(c.T_WE) {}
  opt::Gajo gajo;
  opt::PredictionTimer timer;
  bool batch;  // batch-graph: Ceres re-solves the window after every measurement
  Eigen::Isometry3d T_WE;
};

// [1] Share of the drone's nominal extent that CCT's box spans (the blade tips' sparse events
// fall outside it): measured once as w Z / (f L) on indoor_default, t = 3-4 s (0.80 along x,
// 0.85 along y; 0.88 / 0.83 for the Mavic 2 and 0.79 / 0.85 at far distance). EventDodge-S knows
// its obstacle's geometry as its detector sees it; without this factor its depth is 20 % long.
constexpr double kBoxExtentFraction = 0.82;

// [m/s] Radar points slower than this are static clutter, removed before the radar-only
// baseline clusters (mDrone's static-reflection removal); the drone's blades and body move.
constexpr double kStaticDopplerMps = 0.05;

// A current event box of a CCT measurement (the event-mono and event-stereo inputs).
bool has_current_box(const tracker::DroneMeasurement& dm) {
  namespace tf = tracker::flags;
  return (dm.flags & tf::kEventValid) != 0 && (dm.flags & tf::kEventStale) == 0;
}

// EventDodge-D: a second CCT on the second camera, paired with the first camera's box of the
// same slice.
struct StereoMethod {
  StereoMethod(const tracker::Params& p, const geometry::Calibration& view_2,
               const geometry::Calibration& c)
      : cct_2(p, view_2),
        rig{geometry::PinholeCamera(c.camera), geometry::PinholeCamera(view_2.camera),
            c.second_camera->T_EE2},
        T_WE(c.T_WE) {}
  tracker::Cct cct_2;
  StereoRig rig;
  Eigen::Isometry3d T_WE;
  // The first camera's latest current box: its slice stamp, centre and CCT's time for it.
  std::int64_t box_1_stamp_ns = -1;
  Eigen::Vector2d box_1_px = Eigen::Vector2d::Zero();
  double box_1_cct_ms = 0.0;
};

}  // namespace

MonocularDepthParams drone_extent(double extent_x_m, double extent_y_m) {
  MonocularDepthParams p;
  p.drone_extent_x_m = kBoxExtentFraction * extent_x_m;
  p.drone_extent_y_m = kBoxExtentFraction * extent_y_m;
  return p;
}

MonocularDepthParams drone_extent(const scenario::DroneModel& model, const Eigen::Matrix3d& R_EW) {
  Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
  auto add = [&](const Eigen::Vector3d& p_W) {
    const Eigen::Vector3d p_E = R_EW * p_W;
    lo = lo.cwiseMin(p_E.head<2>());
    hi = hi.cwiseMax(p_E.head<2>());
  };
  for (const auto& r : model.rotors) {
    for (const Eigen::Vector3d& d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(-1, 0, 0),
                                     Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, 0)}) {
      add(r.p_in_D + r.radius_m * d);
    }
  }
  for (int sx : {-1, 1}) {
    for (int sy : {-1, 1}) {
      add(Eigen::Vector3d(0.5 * sx * model.size_m.x(), 0.5 * sy * model.size_m.y(), 0.0));
    }
  }
  return drone_extent(hi.x() - lo.x(), hi.y() - lo.y());
}

void run_methods(const EngineSetup& setup, InputSource& source, RunResult& result) {
  using Clock = std::chrono::steady_clock;
  const std::vector<std::string> methods = validated_methods(setup.methods);
  const geometry::Calibration& calibration = setup.calibration;
  const opt::Params& oparams = setup.optimizer;
  const geometry::PinholeCamera camera(calibration.camera);
  const Eigen::Vector3d camera_W = calibration.T_WE.translation();
  const MonocularDepthParams& mono = setup.mono;

  // Methods.
  std::vector<MethodState> states(methods.size());
  std::vector<std::unique_ptr<GajoMethod>> gajos(methods.size());
  std::unique_ptr<EkfFusion> ekf;
  std::unique_ptr<RadarClusterTracker> radar_tracker;
  std::unique_ptr<NaiveFrontEnd> naive;
  std::unique_ptr<StereoMethod> stereo;
  bool need_cct = false;
  for (std::size_t k = 0; k < methods.size(); ++k) {
    states[k].name = methods[k];
    need_cct = need_cct || uses_cct(methods[k]);
    if (methods[k] == "mmeloc" || methods[k] == "mmeloc-fixed" || methods[k] == "batch-graph" ||
        methods[k] == "gajo-no-cct") {
      opt::Params p = oparams;
      p.window.adaptive = methods[k] != "mmeloc-fixed" && methods[k] != "batch-graph";
      gajos[k] = std::make_unique<GajoMethod>(p, calibration, methods[k] == "batch-graph");
      if (methods[k] == "gajo-no-cct") naive = std::make_unique<NaiveFrontEnd>();
    } else if (methods[k] == "event-stereo") {
      const std::optional<geometry::Calibration> view_2 = geometry::second_camera_view(calibration);
      if (!view_2 || !source.has_second_camera()) {
        throw std::invalid_argument(
            "event-stereo needs a second camera: the calibration's second_camera and its events "
            "(the simulator has them; the file-based run reads one camera)");
      }
      stereo = std::make_unique<StereoMethod>(setup.tracker, *view_2, calibration);
    } else if (methods[k] == "ekf") {
      ekf = std::make_unique<EkfFusion>(oparams.factors, calibration);
    } else if (methods[k] == "radar-only") {
      radar_tracker = std::make_unique<RadarClusterTracker>(RadarClusterParams{});
    }
  }

  tracker::Cct cct(setup.tracker, calibration);
  double cct_busy_ms = 0.0;
  std::int64_t now_ns = setup.start_ns;  // sensor time of the latest input

  // IMU samples up to `t_ns` to every GAJO (the node receives them as they are published).
  auto feed_imu = [&](std::int64_t t_ns) {
    while (const std::optional<opt::ImuSample> s = source.next_imu(t_ns)) {
      for (std::size_t k = 0; k < methods.size(); ++k) {
        if (!gajos[k]) continue;
        const auto a = Clock::now();
        gajos[k]->gajo.feed_imu(*s);
        states[k].busy_ms += elapsed_ms(a, Clock::now());
      }
      ++result.imu_samples;
    }
  };

  // A GAJO prediction into its method's record.
  auto record_prediction = [&](std::size_t k, const opt::Location& out) {
    GajoMethod& g = *gajos[k];
    ++states[k].outputs;
    g.timer.on_output(out.status, now_ns);
    if (has_position(out.status)) states[k].positions.push_back({out.stamp_ns, out.p_W});
  };

  // One measurement to GAJO method k, as the optimizer node takes it: its output is recorded.
  auto feed_gajo = [&](std::size_t k, const opt::Measurement& m) -> std::optional<Output> {
    GajoMethod& g = *gajos[k];
    g.timer.on_measurement(m.stamp_ns, now_ns);
    opt::Location loc = g.gajo.feed_measurement(m);
    if (g.batch && has_position(loc.status) && g.gajo.window().size() > 0) {
      // The same window solved in full by Ceres: every factor re-linearised each iteration.
      const opt::CeresWindowResult r = opt::solve_window_with_ceres(g.gajo.window().snapshot());
      if (r.usable && !r.x.empty()) {
        loc.t_ED = r.x.back();
        loc.p_W = g.T_WE * loc.t_ED;
      }
    }
    ++states[k].outputs;
    g.timer.on_output(loc.status, now_ns);
    if (has_position(loc.status)) return Output{loc.stamp_ns, loc.p_W};
    return std::nullopt;
  };

  // One tracker measurement to every CCT-based method; `cct_ms` is CCT's time for the input
  // that produced it (the methods run one after another here, each as if alone after CCT).
  auto feed_measurement = [&](const tracker::DroneMeasurement& dm, double cct_ms) {
    ++result.measurements;
    const std::optional<opt::Measurement> m = measurement_from_tracker(dm);
    for (std::size_t k = 0; k < methods.size(); ++k) {
      MethodState& st = states[k];
      const std::string& name = methods[k];
      if (!uses_cct(name) || name == "event-stereo") continue;
      const auto a = Clock::now();
      std::optional<Output> out;
      bool produced = false;
      if (gajos[k]) {
        if (!m) continue;  // the optimizer node skips it
        out = feed_gajo(k, *m);
        produced = true;
      } else if (name == "ekf") {
        if (!m) continue;
        const opt::Location loc = ekf->feed(*m);
        ++st.outputs;
        produced = true;
        if (has_position(loc.status)) out = Output{loc.stamp_ns, loc.p_W};
      } else if (name == "cct-only") {
        namespace tf = tracker::flags;
        const bool ok = (dm.flags & tf::kRadarValid) != 0 && (dm.flags & tf::kRadarStale) == 0 &&
                        (dm.flags & tf::kEventValid) != 0 && dm.p_E.allFinite();
        if (ok) {
          out = Output{dm.event_stamp_ns, calibration.T_WE * dm.p_E};
          ++st.outputs;
          produced = true;
        }
      } else if (name == "event-mono") {
        if (has_current_box(dm)) {
          BoxObservation box;
          box.centre_px = {dm.box_cx, dm.box_cy};
          box.width_px = dm.box_width;
          box.height_px = dm.box_height;
          if (const auto p_E = monocular_position(camera, mono, box)) {
            out = Output{dm.event_stamp_ns, calibration.T_WE * *p_E};
            ++st.outputs;
            produced = true;
          }
        }
      }
      const auto b = Clock::now();
      st.busy_ms += elapsed_ms(a, b);
      if (produced) st.latencies_ms.push_back(cct_ms + elapsed_ms(a, b));
      if (out) st.positions.push_back(*out);
    }
  };

  // The optimizer node's prediction thread, on sensor time.
  auto poll_predictions = [&] {
    for (std::size_t k = 0; k < methods.size(); ++k) {
      if (!gajos[k]) continue;
      GajoMethod& g = *gajos[k];
      const auto stamp = g.timer.due(now_ns);
      if (!stamp) continue;
      const auto a = Clock::now();
      const opt::Location loc = g.gajo.predict(*stamp);
      states[k].busy_ms += elapsed_ms(a, Clock::now());
      ++states[k].predictions;
      record_prediction(k, loc);
    }
  };

  std::vector<Eigen::Vector3d> points_E;
  source.play(
      [&](std::int64_t /*begin_us*/, std::int64_t end_us, std::span<const event_driver::Event> ev) {
        ++result.slices;
        result.events += ev.size();
        now_ns = std::max(now_ns, end_us * 1000);
        feed_imu(now_ns);
        if (need_cct) {
          const auto a = Clock::now();
          const auto dm = cct.feed_events(ev, end_us * 1000);
          const double cct_ms = elapsed_ms(a, Clock::now());
          cct_busy_ms += cct_ms;
          if (dm) feed_measurement(*dm, cct_ms);
          if (stereo && dm && has_current_box(*dm)) {
            stereo->box_1_stamp_ns = dm->event_stamp_ns;
            stereo->box_1_px = {dm->box_cx, dm->box_cy};
            stereo->box_1_cct_ms = cct_ms;
          }
        }
        for (std::size_t k = 0; k < methods.size(); ++k) {
          if (methods[k] != "gajo-no-cct") continue;
          const auto a = Clock::now();
          const std::optional<opt::Measurement> m = naive->feed_events(ev, end_us * 1000);
          std::optional<Output> out;
          if (m) out = feed_gajo(k, *m);
          const auto b = Clock::now();
          states[k].busy_ms += elapsed_ms(a, b);
          if (m) states[k].latencies_ms.push_back(elapsed_ms(a, b));
          if (out) states[k].positions.push_back(*out);
        }
        poll_predictions();
      },
      [&](std::int64_t stamp_ns, std::span<const radar_driver::RadarPoint> pts) {
        ++result.scans;
        result.radar_points += pts.size();
        now_ns = std::max(now_ns, stamp_ns);
        feed_imu(now_ns);
        if (need_cct) {
          const auto a = Clock::now();
          const auto dm = cct.feed_radar(stamp_ns, pts);
          const double cct_ms = elapsed_ms(a, Clock::now());
          cct_busy_ms += cct_ms;
          if (dm) feed_measurement(*dm, cct_ms);
        }
        for (std::size_t k = 0; k < methods.size(); ++k) {
          if (methods[k] == "event-stereo") {
            const auto a = Clock::now();
            stereo->cct_2.feed_radar(stamp_ns, pts);  // boxes come from slices only
            states[k].busy_ms += elapsed_ms(a, Clock::now());
          } else if (methods[k] == "gajo-no-cct") {
            const auto a = Clock::now();
            naive->feed_radar(stamp_ns, pts);
            states[k].busy_ms += elapsed_ms(a, Clock::now());
          }
        }
        for (std::size_t k = 0; k < methods.size(); ++k) {
          if (methods[k] != "radar-only") continue;
          const auto a = Clock::now();
          points_E.clear();
          for (const auto& p : pts) {
            const Eigen::Vector3d p_R(p.x, p.y, p.z);
            if (p_R.allFinite() && std::abs(p.doppler) >= kStaticDopplerMps) {
              points_E.push_back(calibration.T_ER * p_R);
            }
          }
          const auto pos = radar_tracker->feed(stamp_ns, points_E);
          const auto b = Clock::now();
          states[k].busy_ms += elapsed_ms(a, b);
          ++states[k].outputs;
          states[k].latencies_ms.push_back(elapsed_ms(a, b));
          if (pos) states[k].positions.push_back({stamp_ns, calibration.T_WE * *pos});
        }
      },
      // The second camera's slice of the interval just played: its CCT's box with the first's.
      // Without event-stereo none is asked for (the simulator then renders one camera).
      !stereo ? InputSource::SliceFn{}
      : [&](std::int64_t /*begin_us*/, std::int64_t end_us,
            std::span<const event_driver::Event> ev) {
        for (std::size_t k = 0; k < methods.size(); ++k) {
          if (methods[k] != "event-stereo") continue;
          StereoMethod& sm = *stereo;
          const auto a = Clock::now();
          const auto dm = sm.cct_2.feed_events(ev, end_us * 1000);
          std::optional<Eigen::Vector3d> p_E;
          const bool paired =
              dm && has_current_box(*dm) && dm->event_stamp_ns == sm.box_1_stamp_ns;
          if (paired) p_E = triangulate_midpoint(sm.rig, sm.box_1_px, {dm->box_cx, dm->box_cy});
          const auto b = Clock::now();
          states[k].busy_ms += elapsed_ms(a, b);
          if (p_E) {
            ++states[k].outputs;
            states[k].latencies_ms.push_back(sm.box_1_cct_ms + elapsed_ms(a, b));
            states[k].positions.push_back({dm->event_stamp_ns, sm.T_WE * *p_E});
          }
        }
      });

  result.truth = source.truth();
  const double seconds = source.span_s();
  for (std::size_t k = 0; k < methods.size(); ++k) {
    MethodState& st = states[k];
    MethodResult r;
    r.method = st.name;
    r.outputs = st.outputs;
    r.predictions = st.predictions;
    evaluation::Trajectory est;
    est.reserve(st.positions.size());
    for (const auto& p : st.positions) est.push_back({p.stamp_ns, p.p_W});
    std::stable_sort(est.begin(), est.end(),
                     [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
    const evaluation::Alignment al = evaluation::align(est, result.truth);
    r.unaligned = al.unaligned;
    r.scored = al.pairs.size();
    r.error = evaluation::trajectory_error(al);
    for (const auto& pr : al.pairs) {
      r.bias_W += (pr.estimate - pr.truth) / static_cast<double>(al.pairs.size());
      r.track.push_back({pr.stamp_ns, pr.estimate, pr.truth, (pr.truth - camera_W).norm(),
                         truth_speed_at(result.truth, pr.stamp_ns)});
    }
    r.updates_per_s = seconds > 0 ? static_cast<double>(r.scored) / seconds : 0.0;
    r.latency = latency_stats(st.latencies_ms);
    r.latencies_ms = std::move(st.latencies_ms);
    const double busy = st.busy_ms + (uses_cct(st.name) ? cct_busy_ms : 0.0);
    r.cpu_cores = seconds > 0 ? busy * 1e-3 / seconds : 0.0;
    result.methods.push_back(std::move(r));
  }
}

}  // namespace mmeloc::evaluate
