#pragma once
// What the DXF writers of export/ (dxf_export.cpp, block_files.cpp) share through dxflib: the
// file itself, written atomically, with its header (unit, handle seed), tables (the file's layers)
// and blocks section, and an entity's layer attributes. The file is AutoCAD 2000 (AC1015) ASCII.
#include <functional>
#include <string>
#include <vector>

class DL_Dxf;
class DL_WriterA;
struct DL_Attributes;

namespace ff {

struct DxfLayer {
  std::string name;
  int colour;  // AutoCAD colour index
};

// $INSUNITS of a length unit: "m" -> 6, "mm" -> 4, "cm" -> 5, "ft" -> 2, "in" -> 1; throws
// ff::Error for any other.
int dxfInsUnits(const std::string& unit);

// The header, the tables (layer "0", then `layers` in order) and the blocks section, before
// the entities. dxflib's own header states $HANDSEED = FFFF, which a file of more than ~30k
// entities exceeds (AutoCAD then asks to repair it): the seed written here lies above every
// handle of a file with `entities` entities.
void writeDxfTables(DL_Dxf& dxf, DL_WriterA& dw, const std::string& unit, const std::vector<DxfLayer>& layers,
                    long entities);

// The attributes of an entity on `layer` (colour and line type by layer).
DL_Attributes dxfOnLayer(const char* layer);

// Writes the DXF file `path` through writePathAtomically (atomic_file.h): the tables above, then
// write_entities (which writes the ENTITIES section), the objects and the end of file. dxflib's
// DL_Dxf is value-initialised (it leaves the standard text style's handle, which the DIMSTYLE
// table writes, uninitialised otherwise). Throws ff::Error naming the file when it cannot be
// written, and what write_entities throws (no file is left then).
void writeDxfFile(const std::string& path, const std::string& unit, const std::vector<DxfLayer>& layers, long entities,
                  const std::function<void(DL_Dxf& dxf, DL_WriterA& dw)>& write_entities);

}  // namespace ff
