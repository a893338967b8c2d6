#include "formfinding/export/occt_exchange.h"

#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_Printer.hxx>

#include "formfinding/base/error.h"

namespace ff {

std::mutex& occtDataExchangeMutex() {
  static std::mutex m;
  return m;
}

void OcctStaticParameters::set(const char* name, const char* value) {
  const char* old = Interface_Static::CVal(name);
  strings_.emplace_back(name, old ? old : "");
  Interface_Static::SetCVal(name, value);
}

void OcctStaticParameters::set(const char* name, int value) {
  ints_.emplace_back(name, Interface_Static::IVal(name));
  Interface_Static::SetIVal(name, value);
}

OcctStaticParameters::~OcctStaticParameters() {
  for (auto it = strings_.rbegin(); it != strings_.rend(); ++it)
    if (!it->second.empty()) Interface_Static::SetCVal(it->first.c_str(), it->second.c_str());
  for (auto it = ints_.rbegin(); it != ints_.rend(); ++it) Interface_Static::SetIVal(it->first.c_str(), it->second);
}

OcctUnit occtUnit(const std::string& unit) {
  static const OcctUnit units[] = {
      {"m", "M", 1.0}, {"mm", "MM", 1e-3}, {"cm", "CM", 1e-2}, {"ft", "FT", 0.3048}, {"in", "INCH", 0.0254}};
  for (const auto& u : units)
    if (unit == u.name) return u;
  throw Error("unknown length unit \"" + unit + "\": use m, mm, cm, ft or in");
}

void silenceOcct() {
  static bool done = false;
  if (done) return;
  done = true;
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_Printer));
}

}  // namespace ff
