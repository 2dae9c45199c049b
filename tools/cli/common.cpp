#include "common.hpp"

#include <fstream>

#include "safeplan/atomic_file.hpp"
#include "safeplan/error.hpp"

namespace safeplan::cli {

json costJson(const Cost& c) {
  return {{"weighted_clearance", number(c.clearance.layer1)},
          {"weighted_clearance_layer2", number(c.clearance.layer2)},
          {"awareness", number(c.awareness.layer1)},
          {"awareness_layer2", number(c.awareness.layer2)}};
}

json pathCostJson(const PathCost& c, const DistanceEngine& engine) {
  if (!c.valid || c.total.empty()) return nullptr;
  json out = costJson(c.total);
  // The segment whose weighted clearance is the path's (layer 1 is the minimum over them).
  const SegmentCost* limiting = nullptr;
  for (const SegmentCost& s : c.segments) {
    if (limiting == nullptr || s.cost.clearance.layer1 < limiting->cost.clearance.layer1) limiting = &s;
  }
  const ClearanceResult& r = limiting->clearance;
  out["clearance"] = number(r.clearance);
  out["weight"] = r.weight;
  out["link"] = r.link_slot >= 0 ? json(engine.model().links()[static_cast<std::size_t>(
                                       engine.linkSlots()[static_cast<std::size_t>(r.link_slot)])].name)
                                 : json(nullptr);
  out["obstacle"] = r.obstacle >= 0 ? json(engine.obstacles()[static_cast<std::size_t>(r.obstacle)].name) : json(nullptr);
  return out;
}

void writeWhole(const std::string& path, const std::string& text, const std::string& field) {
  AtomicFile file(path, field);
  {
    std::ofstream out(file.path(), std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path, 0, field, "cannot write the output file (does its folder exist?)");
    out << text;
    out.flush();
    if (!out) throw InputError(path, 0, field, "writing the output file failed");
  }
  file.commit();
}

}  // namespace safeplan::cli
