#pragma once
// What perception takes and gives: the options of every stage, the prepared cloud, the
// segmentation, the tool and container models and their features. Types only, so a header that
// stores or passes perception's results (skills, episodes, JSON, pictures) includes this and not
// the fitter, PCL or Ceres.
#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "tooluse/core/task.hpp"
#include "tooluse/geometry/pca.hpp"
#include "tooluse/geometry/points.hpp"
#include "tooluse/superquadric/fit_options.hpp"

namespace tooluse::perception {

/// Part labels 0..k-1 of every point, ordered along the axis.
using Labels = std::vector<int>;

struct SlicingOptions {
  int bins = 40;
  int min_bins_per_part = 2;
  double min_part_fraction = 0.05;
};

struct PreprocessOptions {
  double voxel_size = 0;                 ///< metres; 0: the extent's diagonal / voxels_per_diagonal
  double voxels_per_diagonal = 90;
  int max_voxels = 2500;                 ///< with an automatic voxel size, coarsen it once to stay near this (0: no cap)
  bool remove_outliers = true;
  int outlier_neighbours = 12;
  double outlier_std_ratio = 2.5;
  int normal_neighbours = 12;
  std::optional<Vector3> viewpoint{};    ///< orient normals towards it (single-view scans)
  int min_points = 30;                   ///< fewer than this after cleaning is an error
};

struct PreparedCloud {
  Points3 points;   ///< cleaned and voxelised
  Points3 normals;  ///< unit, oriented outwards (or towards the viewpoint)
  double voxel_size = 0;
  double diagonal = 0;  ///< of the input's bounding box, after outlier removal
  Eigen::Index input_points = 0, outliers_removed = 0;
  std::vector<std::string> warnings;
};

struct LccpParameters {
  double seed_voxels = 6;          ///< supervoxel seed spacing, in voxels of the prepared cloud
  double concavity_degrees = 10;   ///< seams sharper than this are cuts
  double normal_importance = 4;
};

struct SegmentOptions {
  int max_parts = 5;          ///< for LCCP
  int max_slices = 3;         ///< parts along an axis
  double min_part_fraction = 0.05;
  bool use_lccp = true;
  std::vector<LccpParameters> lccp_grid{{8, 15, 4}};
  SlicingOptions slicing{.bins = 60};
  bool refine_boundaries = true;
  bool merge_when_unsplit = true;  ///< merge LCCP's pieces by fit when no candidate splits the tool
  double part_price = 0.002;     ///< added to the score per part beyond the first, times the diagonal
  double residual_cap = 0.03;    ///< a point's distance counts at most this, times the diagonal
  /// A part whose superquadric is thinner than this many voxels (half-thickness) is scored by the
  /// distance to its surface, a thicker one by the radial distance.
  double thin_part_voxels = 1.0;
  superquadric::FitOptions scoring_fit =
      superquadric::clutter_outliers({.max_explore_points = 60, .max_final_points = 150, .similarity_switching = false});
};

struct SegmentationCandidate {
  Labels labels;
  int parts = 0;
  std::string method;   ///< "lccp(seed, concavity)" or "slicing(axis k)"
  double score = 0;     ///< lower is better (metres)
};

struct Segmentation {
  Labels labels;
  int parts = 0;
  std::string method;
  double score = 0;
  std::vector<SegmentationCandidate> candidates;  ///< every one considered, in the order tried
};

struct Cavity {
  Vector3 up = Vector3::UnitZ();
  double volume = 0;      ///< cubic metres held
  double max_depth = 0;   ///< deepest water (metres)
  double wet_area = 0;    ///< square metres under water deeper than a third of the deepest
  double footprint = 0;   ///< square metres of cells with points
  double spill_height = 0;  ///< the water level at the deepest point, along `up` from the origin
  Vector3 deepest = Vector3::Zero();  ///< the surface point under the deepest water
};

/// A cone of directions: its unit axis and half-angle (radians). The default admits every direction.
struct DirectionCone {
  Vector3 axis = Vector3::UnitZ();
  double half_angle = std::numbers::pi;
  bool admits(const Vector3& d) const { return axis.dot(d.normalized()) >= std::cos(half_angle) - 1e-12; }
};

/// A value with how sure perception is of it (0..1) and the part it came from (−1: the whole tool).
template <class T>
struct Feature {
  T value{};
  double confidence = 0;
  int part = -1;
};

struct ToolPart {
  std::vector<int> points;      ///< indices into ToolModel::points
  PrincipalAxes axes;           ///< of the part's points
  Vector3 extent = Vector3::Zero();      ///< ranges along the axes (longest first)
  Vector3 box_centre = Vector3::Zero();  ///< centre of those ranges, cloud frame
  superquadric::SuperquadricModel shape;
  double fit_rms = 0, fit_inliers = 0;
  Cavity cavity;  ///< the turn in which the part holds the most
  double handle_score = 0, scrape_score = 0, scoop_score = 0, cut_score = 0;
  double task_score(Task t) const { return t == Task::scrape ? scrape_score : t == Task::scoop ? scoop_score : cut_score; }
};

struct ToolModel {
  Points3 points;                 ///< the prepared cloud, cloud frame (metres)
  Labels labels;                  ///< part of every point
  std::vector<ToolPart> parts;
  Eigen::MatrixXi adjacency;      ///< 1 where two parts touch
  PrincipalAxes axes;             ///< of the whole tool
  double voxel_size = 0, diagonal = 0;
  std::string segmentation;       ///< which method produced the labels
  /// Teeth across the tool's far end, counted on the raw cloud by `count_end_teeth` (a fork's
  /// tines; 1 for a solid end, 0 when not counted).
  int end_teeth = 0;
  std::vector<std::string> warnings;
};

struct ToolModelOptions {
  superquadric::FitOptions part_fit = superquadric::clutter_outliers(
      {.model = superquadric::ModelChoice::superellipsoid, .max_explore_points = 100, .max_final_points = 400});
  double cavity_cell_voxels = 1.0;
};

/// Where the tool is held and what does the work, for one task. Points and directions are in the
/// cloud's frame, metres.
struct ToolFeatures {
  Task task = Task::scrape;
  bool usable = false;
  std::string reason;                   ///< why it is not usable (or empty)
  int handle_part = -1, action_part = -1;
  double task_score = 0;                ///< how fit the action part looks for the task (0..1)
  Feature<Vector3> grasp_point;
  Feature<Eigen::Isometry3d> grasp_frame;  ///< z along the handle towards the head
  Feature<Vector3> tip, heel, action_centre;
  Feature<Vector3> major_axis;          ///< unit, from the handle towards the head
  Feature<Vector3> blade_point, blade_direction;  ///< cut only: the edge's middle, along it towards the tip
  Feature<Vector3> edge_down;           ///< cut only: from the spine towards the edge
  /// cut only: on the edge's line, as far towards the tip as the edge keeps its depth at the blade
  /// point (a chef's knife's edge curves up over its last half, a table knife's hardly at all)
  Feature<Vector3> full_edge_end;
  Feature<Vector3> face_normal;         ///< scrape: the flat face's normal
  Feature<Vector3> scoop_up;            ///< scoop: the opening of the bowl
  /// The task frame in the cloud frame: z is the direction to point up in the world while doing the
  /// task (the bowl's opening, the blade's spine, the face's normal), x along the tool towards its
  /// head, the origin at the point that does the work.
  Feature<Eigen::Isometry3d> tool_T_task;
};

struct ToolFeatureOptions {
  double min_task_score = 0.3;  ///< below this the tool is reported unusable for the task
  double band_voxels = 1.0;     ///< thickness of the end bands that give tip and heel
};

/// A superellipse |u/a|^(2/ε) + |v/b|^(2/ε) = 1 in the rim plane; a circle when a = b, ε = 1.
struct Rim {
  Vector3 centre = Vector3::Zero();          ///< the aperture centre, at the rim's height
  Vector3 normal = Vector3::UnitZ();         ///< the opening axis
  Vector3 major_direction = Vector3::UnitX();  ///< in the plane, along a
  double a = 0, b = 0, exponent = 1;
  double rms = 0;                            ///< radial residual of the rim points (metres)
  int points = 0;                            ///< rim points used
  double coverage = 0;                       ///< fraction of the 36 angular sectors with rim points
  bool circle = true;                        ///< a circle was fitted (too little coverage, or no better)
  double radius() const { return 0.5 * (a + b); }
  /// The rim point at parameter t (radians).
  Vector3 at(double t) const {
    const double c = std::cos(t), s = std::sin(t);
    const double u = a * std::copysign(std::pow(std::abs(c), exponent), c), v = b * std::copysign(std::pow(std::abs(s), exponent), s);
    return centre + u * major_direction + v * normal.cross(major_direction);
  }
};

struct ContainerModel {
  Points3 points;
  double voxel_size = 0, diagonal = 0;
  Cavity cavity;               ///< along the opening axis
  Rim rim;
  double depth = 0;            ///< from the rim down to the inner bottom
  Vector3 bottom = Vector3::Zero();  ///< the inner bottom under the aperture centre
  double depth_confidence = 0;
  bool depth_is_lower_bound = false;  ///< the inner bottom was not seen: `depth` is only a bound from below
  std::optional<superquadric::FitResult> shape;  ///< the superparaboloid fitted to the whole cloud
  std::vector<std::string> warnings;
};

struct ContainerOptions {
  double cavity_cell_voxels = 2.5;
  double rim_band_voxels = 1.0;   ///< thickness of the top band taken as the rim
  /// Where the opening may face, in the cloud's frame. Every direction by default (a cloud stored
  /// upside down or on its side works); a container known to stand upright sets a cone about its
  /// up, so the scanned front half of a tall jug is not read as a trough lying on its back.
  DirectionCone opening_within{};
  bool fit_shape = true;          ///< also fit a superparaboloid (the classic container model)
  superquadric::FitOptions shape_fit = superquadric::clutter_outliers(
      {.model = superquadric::ModelChoice::superparaboloid, .max_explore_points = 150, .max_final_points = 600});
};

struct PerceptionOptions {
  PreprocessOptions preprocess{};
  /// Containers keep every voxel: their depth is read under the aperture, where a coarser grid
  /// blurs the inner bottom into the walls.
  PreprocessOptions container_preprocess{.max_voxels = 0};
  SegmentOptions segment{};
  ToolModelOptions tool_model{};
  ToolFeatureOptions tool_features{};
  ContainerOptions container{};
};

struct ToolPerception {
  PreparedCloud cloud;
  Segmentation segmentation;
  ToolModel model;
  ToolFeatures features;
  std::vector<std::string> warnings;  ///< from every stage
  double time_ms = 0;
};

struct ContainerPerception {
  PreparedCloud cloud;
  ContainerModel model;
  std::vector<std::string> warnings;
  double time_ms = 0;
};

}  // namespace tooluse::perception
