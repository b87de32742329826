// SegmentParams as JSON: the "parameters" object of the report, and the
// file `sherd segment --params` reads (the same keys, any subset).
#pragma once

#include "sherd/pipeline.h"

#include <nlohmann/json.hpp>

#include <filesystem>

namespace sherd {

/// Visits every scalar parameter as (name, field, help): the one list that
/// the JSON reader and writer and the CLI flags share. The thresholds ϖ and
/// ϖ_fit (a number or automatic) are listed by for_each_threshold.
template <class Params, class Visit>
void for_each_param(Params& p, Visit&& visit) {
  visit("analysis_vertices", p.resampling.analysis_vertices,
        "fragments are analysed at the edge length of a uniform mesh of this many vertices over their surface");
  visit("resample_above", p.resampling.resample_above,
        "meshes with more than this many times analysis_vertices are resampled to it (finer ones are analysed as they are)");
  visit("smoothing_iterations", p.smoothing.iterations, "Laplace smoothing iterations (paper: 3)");
  visit("omega", p.growing.omega, "region growing: weight of the local angle term, 0..1");
  visit("beta", p.growing.beta, "region growing: proximity threshold, degrees");
  visit("noise_face_size", p.noise.min_vertices, "K: faces with fewer vertices merge into a neighbour (paper: 10)");
  visit("thin_face_width", p.thin.min_width, "faces narrower than this many rings dissolve (0: off)");
  visit("edge_strip_width", p.seams.strip_width,
        "strips narrower than this between an original and a fracture face dissolve into them (0: off)");
  visit("ball_radius", p.roughness.ball_radius, "r: roughness ball radius, in mean edge lengths");
  visit("ball_radius_max_factor", p.roughness_scale.max_factor,
        "scale check: largest ball tried, times ball_radius, in steps of a quarter (1: off, the ball as given)");
  visit("scale_switch_share", p.roughness_scale.switch_share,
        "scale check: share of the vertices a larger ball must turn from original to fracture to be used");
  visit("connected_ball", p.roughness.connected_ball, "roughness ball connected through the mesh (0: Euclidean)");
  visit("fit_residual", p.roughness.fit_residual,
        "judge faces by the normal-fit residual, which smooth bends pass (0: by e_kr, as the paper)");
  visit("roughness_floor", p.threshold.log_floor, "automatic threshold: floor under e_kr before the log");
  visit("roughness_threshold_min", p.threshold.minimum, "automatic threshold: smallest value");
  visit("roughness_threshold_max", p.threshold.maximum, "automatic threshold: largest value");
  visit("fit_floor", p.fit_threshold.log_floor, "automatic fit threshold: floor under the residual before the log");
  visit("fit_threshold_min", p.fit_threshold.minimum, "automatic fit threshold: smallest value");
  visit("fit_threshold_max", p.fit_threshold.maximum, "automatic fit threshold: largest value");
  visit("tau", p.face_types.tau, "share of rough points above which a face is fracture");
  visit("seam_rings", p.face_types.seam_rings, "rings along seams left out of a face's rough share");
  visit("gamma", p.merging.gamma, "merge adjacent same-type faces whose normals differ less, degrees");
  visit("rho", p.merging.rho, "cylinder rule: smooth share of a seam above which original faces merge");
  visit("splinter_share", p.merging.splinter_share,
        "faces smaller than this share of the vertices join their longest-seam neighbour (0: off)");
  visit("plane_ratio", p.merging.plane_ratio,
        "narrow fracture faces merge when their union fits one plane within this many times the parts' RMS (0: off)");
  visit("plane_strip_rings", p.merging.strip_rings, "rings a fracture face must reach to be wide: rule e joins narrower ones, rule f splits wider ones");
  visit("split_ratio", p.merging.split_ratio,
        "wide fracture faces split in two when one plane fits them this many times worse than two (RMS; 0: off)");
  visit("split_share", p.merging.split_share, "smallest part a fracture face splits into, as a share of the vertices");
  visit("rough_patch_factor", p.patches.factor,
        "original faces split off connected patches whose roughness exceeds this many times the threshold");
  visit("rough_patch_share", p.patches.min_share,
        "smallest rough patch split off an original face, as a share of the vertices (0: off)");
  visit("seam_refinement_rings", p.seams.rings,
        "rings each side of an original-fracture seam that may move to the side they continue (-1: off)");
  visit("merge_similar", p.merging.similar_normals, "merging rule a (similar normals) on/off");
  visit("merge_enclosed", p.merging.enclosed_fracture, "merging rule b (enclosed fracture face) on/off");
  visit("cylinder_rule", p.merging.cylinder_rule, "merging rule c (cylinder rule) on/off");
}

/// Visits the two thresholds as (name, params, help): a fixed number, or
/// automatic when `params.fixed` is empty.
template <class Params, class Visit>
void for_each_threshold(Params& p, Visit&& visit) {
  visit("roughness_threshold", p.threshold,
        "varpi: e_kr above which a point is rough: a number, or auto (Otsu on log e_kr)");
  visit("fit_threshold", p.fit_threshold,
        "varpi_fit: fit residual above which a point counts as rough for the face types: a number, or auto (Otsu)");
}

/// Every parameter under its flag name (omega, beta, gamma, ...).
[[nodiscard]] nlohmann::json params_to_json(const SegmentParams& params);

/// Overrides the fields of `params` present in `json`.
/// \throw InvalidParams on an unknown key or a value of the wrong type.
void params_from_json(const nlohmann::json& json, SegmentParams& params);

/// Reads a params file written by params_to_json or by `sherd calibrate`.
/// \throw IoError, InvalidInput naming the file.
[[nodiscard]] SegmentParams read_params_file(const std::filesystem::path& path, SegmentParams defaults = {});

}  // namespace sherd
