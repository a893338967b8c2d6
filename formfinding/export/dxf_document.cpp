#include "formfinding/export/dxf_document.h"

#include <algorithm>
#include <memory>

#include <dl_attributes.h>
#include <dl_codes.h>
#include <dl_dxf.h>
#include <dl_entities.h>
#include <dl_writer_ascii.h>

#include "formfinding/base/atomic_file.h"
#include "formfinding/base/error.h"

namespace ff {

int dxfInsUnits(const std::string& unit) {
  if (unit == "m") return 6;
  if (unit == "mm") return 4;
  if (unit == "cm") return 5;
  if (unit == "ft") return 2;
  if (unit == "in") return 1;
  throw Error("unknown length unit \"" + unit + "\": use m, mm, cm, ft or in");
}

DL_Attributes dxfOnLayer(const char* layer) { return DL_Attributes(layer, 256 /*BYLAYER*/, -1, "BYLAYER", 1.0); }

void writeDxfTables(DL_Dxf& dxf, DL_WriterA& dw, const std::string& unit, const std::vector<DxfLayer>& layers,
                    long entities) {
  dw.comment("formfind (dxflib)");
  dw.sectionHeader();
  dw.dxfString(9, "$ACADVER");
  dw.dxfString(1, "AC1015");
  dw.dxfString(9, "$HANDSEED");
  dw.dxfHex(5, static_cast<int>(std::max(0xFFFFL, 0x1000L + 2 * entities)));
  dw.dxfString(9, "$INSUNITS");
  dw.dxfInt(70, dxfInsUnits(unit));
  dw.dxfString(9, "$MEASUREMENT");
  dw.dxfInt(70, (unit == "ft" || unit == "in") ? 0 : 1);
  dw.sectionEnd();

  dw.sectionTables();
  dxf.writeVPort(dw);
  dw.tableLinetypes(3);
  dxf.writeLinetype(dw, DL_LinetypeData("BYBLOCK", "", 0, 0, 0.0));
  dxf.writeLinetype(dw, DL_LinetypeData("BYLAYER", "", 0, 0, 0.0));
  dxf.writeLinetype(dw, DL_LinetypeData("CONTINUOUS", "Solid line", 0, 0, 0.0));
  dw.tableEnd();
  dw.tableLayers(1 + static_cast<int>(layers.size()));
  dxf.writeLayer(dw, DL_LayerData("0", 0), DL_Attributes("", 7, 0, "CONTINUOUS", 1.0));
  for (const DxfLayer& layer : layers)
    dxf.writeLayer(dw, DL_LayerData(layer.name, 0), DL_Attributes("", layer.colour, 0, "CONTINUOUS", 1.0));
  dw.tableEnd();
  dw.tableStyle(1);
  dxf.writeStyle(dw, DL_StyleData("standard", 0, 2.5, 1.0, 0.0, 0, 2.5, "txt", ""));
  dw.tableEnd();
  dxf.writeView(dw);
  dxf.writeUcs(dw);
  dw.tableAppid(1);
  dxf.writeAppid(dw, "ACAD");
  dw.tableEnd();
  dxf.writeDimStyle(dw, 1, 1, 1, 1, 1);
  dxf.writeBlockRecord(dw);
  dw.tableEnd();
  dw.sectionEnd();

  dw.sectionBlocks();
  dxf.writeBlock(dw, DL_BlockData("*Model_Space", 0, 0.0, 0.0, 0.0));
  dxf.writeEndBlock(dw, "*Model_Space");
  dxf.writeBlock(dw, DL_BlockData("*Paper_Space", 0, 0.0, 0.0, 0.0));
  dxf.writeEndBlock(dw, "*Paper_Space");
  dxf.writeBlock(dw, DL_BlockData("*Paper_Space0", 0, 0.0, 0.0, 0.0));
  dxf.writeEndBlock(dw, "*Paper_Space0");
  dw.sectionEnd();
}

namespace {

// dxflib leaves DL_Dxf's handle of the standard text style uninitialised (it sets it only for a
// style named "Standard", and ours is "standard"), and writeDimStyle writes it (group 340): the file
// would hold whatever the stack held. Value-initialising this wrapper, ZeroedDxf(), zero-fills the
// object before DL_Dxf's constructor runs, so that handle is always written as 0.
struct ZeroedDxf : DL_Dxf {};

}  // namespace

void writeDxfFile(const std::string& path, const std::string& unit, const std::vector<DxfLayer>& layers, long entities,
                  const std::function<void(DL_Dxf& dxf, DL_WriterA& dw)>& write_entities) {
  writePathAtomically(
      path,
      [&](const std::string& tmp) {
        ZeroedDxf dxf = ZeroedDxf();
        std::unique_ptr<DL_WriterA> dw(dxf.out(tmp.c_str(), DL_Codes::AC1015));
        if (!dw) return false;
        writeDxfTables(dxf, *dw, unit, layers, entities);
        write_entities(dxf, *dw);
        dxf.writeObjects(*dw);
        dxf.writeObjectsEnd(*dw);
        dw->dxfEOF();
        dw->close();
        return !dw->openFailed();
      },
      "DXF file");
}

}  // namespace ff
