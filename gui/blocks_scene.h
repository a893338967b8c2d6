#pragma once
// The 3D view's scene of masonry blocks (formfinding/export/voussoirs.h), built on the CPU like
// shell_scene.h: every block face in triangles (ff::triangulatePolygon), flat shaded, coloured by
// the block's largest joint angle (between a member and its joint's normal, degrees) on a
// sequential scale from 0 to the larger of the friction angle and the largest angle; the edges
// where two faces of different kinds meet (the blocks' outlines on both surfaces and their
// vertical edges) as dark lines, lifted 0.001 diagonal off the faces.
#include "formfinding/export/voussoirs.h"
#include "gui/shell_scene.h"

namespace ffgui {

struct BlocksDisplay {
  ff::Voussoirs blocks;
  ff::JointAngleSummary joints;
  double friction_deg = 30;
};

ShellScene buildBlocksScene(const BlocksDisplay& display);

}  // namespace ffgui
