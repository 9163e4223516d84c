#include "gesture_learning/common/feature_graph.h"

namespace gesture_learning::common {

const char* vertexKindName(VertexKind kind) {
  switch (kind) {
    case VertexKind::Head: return "head";
    case VertexKind::Torso: return "torso";
    case VertexKind::LeftShoulder: return "left_shoulder";
    case VertexKind::RightShoulder: return "right_shoulder";
    case VertexKind::LeftElbow: return "left_elbow";
    case VertexKind::RightElbow: return "right_elbow";
    case VertexKind::LeftHand: return "left_hand";
    case VertexKind::RightHand: return "right_hand";
    case VertexKind::Detail: return "detail";
  }
  return "unknown";
}

}  // namespace gesture_learning::common
