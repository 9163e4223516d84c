#include "gesture_learning/recognition/config.h"

#include "gesture_learning/recognition/model.h"

namespace gesture_learning::recognition {

using common::Range;

common::SettingGroup recognitionSettings(RecognitionConfig& c) {
  common::SettingGroup g("recognition");
  // Frame distance = mean cost per compared element (body-part vertices by kind, DETAIL vertices matched per hand,
  // edges keyed by the kinds of their ends); positions and lengths in head heights.
  AffinityParams& a = c.affinity;
  g.add(a.position_weight, {"affinity/position_weight", "per head height", Range::atLeast(0),
                            "cost of vertex displacement"});
  g.add(a.length_weight, {"affinity/length_weight", "per head height", Range::atLeast(0),
                          "cost of edge-length difference"});
  g.add(a.angle_weight, {"affinity/angle_weight", "per rad", Range::atLeast(0),
                         "cost of edge-angle difference, wrapped to [0, pi]"});
  g.add(a.missing_vertex_cost, {"affinity/missing_vertex_cost", "head heights", Range::above(0),
                                "a vertex kind seen in one frame only"});
  g.add(a.missing_edge_cost, {"affinity/missing_edge_cost", "head heights", Range::above(0),
                              "an edge (by its end kinds) seen in one frame only"});
  g.add(a.detail_weight, {"affinity/detail_weight", "", Range::atLeast(0),
                          "weight of a DETAIL vertex's cost relative to a body-part vertex"});
  g.add(a.max_details_per_hand, {"affinity/max_details_per_hand", "", Range::closed(0, 8),
                                 "most confident details per hand that are matched (the exact matching is 2^n)"});
  g.add(a.sigma, {"affinity/sigma", "", Range::above(0), "similarity = exp(-distance / sigma)"});
  g.add(a.threshold, {"affinity/threshold", "", Range::atLeast(0),
                      "distance above which frames are dissimilar: similarity 0"});
  g.add(c.min_frames, {"min_frames", "frames", Range::atLeast(1),
                       "shorter segments are refused with a message (a 1 x 1 matrix carries no temporal pattern)"});
  g.add(c.dtw_band_fraction, {"dtw/band_fraction", "longer sequence", Range::above(0),
                              "tools only: Sakoe-Chiba band of the DTW baseline; >= 1 = none"});
  RecognitionNodeletOptions& n = c.nodelet;
  g.add(n.detectors_file, {"nodelet/detectors_file", "", Range::any(),
                           "detectors.yaml (docs/MODEL_FORMATS.md); \"\" = cannot classify (reported)"});
  g.add(n.classifier_file, {"nodelet/classifier_file", "", Range::any(), "classifier.yaml"});
  g.add(n.expected_class_names, {"nodelet/expected_class_names", "", Range::any(),
                                 "[] = accept the model's; else the model must list exactly these, in this order"});
  g.add(n.expected_substrate_size, {"nodelet/expected_substrate_size", "", Range::atLeast(0),
                                    "0 = accept the model's S; else the model must have this S"});
  g.add(n.buffer_seconds, {"nodelet/buffer_seconds", "s", Range::above(0),
                           "feature graphs older than this (relative to the newest) are dropped"});
  g.add(n.segment_wait_s, {"nodelet/segment_wait_s", "s wall", Range::atLeast(0),
                           "wait this long for the segment's last feature graph to arrive"});
  g.add(n.marker_frame, {"nodelet/marker_frame", "", Range::any(), "tf frame of the text marker: the observed robot"});
  g.add(n.marker_height, {"nodelet/marker_height", "m", Range::any(), "marker z in marker_frame"});
  g.add(n.marker_lifetime, {"nodelet/marker_lifetime", "s", Range::atLeast(0), "the marker stays this long in rviz"});
  g.add(n.text_size, {"nodelet/text_size", "m", Range::above(0), "marker text height"});
  return g;
}

RecognitionConfig loadRecognitionConfig(const std::string& path) {
  RecognitionConfig c;
  common::SettingGroup g = recognitionSettings(c);
  try {
    common::readSettingsFile(path, g);
  } catch (const common::SettingError& e) {
    throw ModelError(e.what());
  }
  return c;
}

void validateParams(const AffinityParams& p, const std::string& source) {
  RecognitionConfig c;
  c.affinity = p;
  try {
    recognitionSettings(c).validate(source);
  } catch (const common::SettingError& e) {
    throw ModelError(e.what());
  }
}

}  // namespace gesture_learning::recognition
