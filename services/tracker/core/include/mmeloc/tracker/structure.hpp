#pragma once
/// @file
/// Drone structure extraction (paper §4.1.3 (ii)). The propeller bins under a box are grouped into
/// 8-connected clusters, one per rotor disc (or per pair of discs that overlap in the image), and
/// an ellipse is fitted to each cluster's outline (cv::fitEllipseDirect on the boundary pixels of
/// the cluster's active pixels - those whose SAE t_r saw an edge within the histogram window): a
/// disc seen head-on is a circle of the disc's radius, tilted by a its minor/major axis ratio is
/// cos a. Reading the SAE instead of the window's events makes the cost proportional to the
/// clusters' area, not to the event rate. Quad-X and hexacopter rotor layouts are axially symmetric
/// about two or three axes, hence point-symmetric about the drone centre with every hub at the same
/// distance from it; the score tests exactly that about the box centre:
///   pairing   P  = mean_i max_j exp(-(|c_j - (2c - c_i)| / (mirror_sigma rbar))^2) A_ij
///             (c_i the clusters' centroids, c the box centre, rbar the mean |c_i - c|,
///              A_ij = min/max ratio of the major axes times that of the minor axes)
///   distances Dc = exp(-(std|c_i - c| / (radius_sigma rbar))^2)
///   layout k  S_k = P Dc m/k over the m = min(N, k) clusters with most events,
/// and the symmetry score is the best S_k over the rotor counts k (and, with accept_merged_pairs,
/// S = P Dc for exactly two clusters: discs merged side by side). For a box at the image border
/// the layout is also scored along the uncut axis alone (the centres projected onto it; along the
/// cut one the box centre and the cut discs' centroids both shift towards the part in view), and
/// the better score holds.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "mmeloc/tracker/micro_motion.hpp"
#include "mmeloc/tracker/params.hpp"
#include "mmeloc/tracker/sae_filter.hpp"
#include "mmeloc/tracker/types.hpp"

namespace mmeloc::tracker {

/// One fitted rotor ellipse.
struct RotorEllipse {
  /// [px] image of E: the centroid of the cluster's propeller bins weighted by their events (a
  /// disc's hub; the midpoint of two discs merged into one cluster), the point the symmetry test
  /// mirrors
  Eigen::Vector2d centre{0.0, 0.0};
  Eigen::Vector2d fit_centre{0.0, 0.0};  ///< [px] the fitted ellipse's centre
  double major_px = 0.0;             ///< [px] full length of the major axis
  double minor_px = 0.0;             ///< [px] full length of the minor axis
  double angle_deg = 0.0;    ///< [deg] direction of the major axis from image x towards y, [0, 180)
  std::uint32_t bins = 0;    ///< propeller bins of the cluster
  std::uint32_t events = 0;  ///< window events in them
};

struct SymmetryScore {
  double score = 0.0;   ///< [0..1]
  int rotor_count = 0;  ///< layout of the best score (2: two merged halves); 0 none
};

/// The symmetry score of ellipses about `centre` (formula in the file comment).
SymmetryScore score_symmetry(std::span<const RotorEllipse> ellipses, const Eigen::Vector2d& centre,
                             const StructureParams& params);

struct StructureResult {
  MicroMotionResult micro_motion;      ///< the box's bins (the extraction's input)
  std::vector<RotorEllipse> ellipses;  ///< one per cluster, largest first
  SymmetryScore symmetry;
};

class StructureExtractor {
 public:
  explicit StructureExtractor(const StructureParams& params);
  ~StructureExtractor();
  StructureExtractor(StructureExtractor&&) noexcept;
  StructureExtractor& operator=(StructureExtractor&&) noexcept;

  /// Clusters the propeller bins of `hist` under `box`, fits their ellipses to the pixels `sae`
  /// saw an edge at in the histogram window ending at now_us, and scores their symmetry about the
  /// box centre.
  StructureResult extract(const Box& box, const MicroMotionHistogram& hist, const SaeFilter& sae,
                          std::int64_t now_us);

 private:
  StructureParams params_;
  struct Scratch;  // OpenCV buffers, kept out of the public header
  std::unique_ptr<Scratch> scratch_;
};

}  // namespace mmeloc::tracker
