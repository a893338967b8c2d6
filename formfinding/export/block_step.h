#pragma once
// Masonry blocks (voussoirs.h) as OpenCASCADE solids: the validity check and the STEP file.
//
// Each block becomes one closed solid of planar faces, one face per block face (its loop as the
// outer wire, in the plane of the loop's Newell normal through its centroid, face tolerance 1e-6).
// The solids share their topology: one vertex per point, one edge per segment, and a joint face
// of two blocks is one face, reversed in the second.
// STEP (AP214, an XDE document so that names survive): an assembly "blocks" with one component
// per block, named "block_<k>" (k = the block's index, the `block` column of blocks.csv), each
// referring to the solid of the same name. Lengths are written unchanged; `unit` ("m", "mm",
// "cm", "ft", "in") is the unit stated in the file.
// OCCT's data exchange settings are process-global: the writer holds occtDataExchangeMutex()
// (occt_exchange.h), as the shell's STEP/IGES writers do.
#include <string>
#include <vector>

namespace ff {

struct Voussoirs;

struct BlockSolidCheck {
  int checked = 0;
  int first_invalid = -1;       // block index of the first solid BRepCheck_Analyzer rejects, or -1
  std::vector<double> volumes;  // per block, OCCT's volume of its solid (BRepGProp)
};
// Builds every block's solid and checks it (BRepCheck_Analyzer, geometric checks included).
// Throws ff::Error when OCCT cannot build a face (a degenerate loop).
BlockSolidCheck checkBlockSolids(const Voussoirs& blocks);

// Checks every block as above and writes the STEP file atomically; throws ff::Error (and leaves no
// file at `path`) for an invalid block (naming it and its vertex), an unknown unit or a write
// failure.
void writeBlocksStep(const Voussoirs& blocks, const std::string& unit, const std::string& path);

}  // namespace ff
