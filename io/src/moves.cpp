#include <nanoplan/io/moves.hpp>
#include <nanoplan/model/names.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>

namespace nanoplan::io {

std::string write_moves_json(const Scene& scene, const std::vector<Step>& steps,
                             const std::vector<TipMove>& moves) {
  using nlohmann::json;
  const ExecutionTime t = execution_time(scene, steps);
  json list = json::array();
  double clock = 0;
  long landings = 0;
  for (const TipMove& m : moves) {
    list.push_back({{"step", m.step},
                    {"object", steps[static_cast<size_t>(m.step)].object},
                    {"kind", to_string(m.kind)},
                    {"from", {m.from.x, m.from.y}},
                    {"to", {m.to.x, m.to.y}},
                    {"seconds", m.seconds},
                    {"start_s", clock}});
    clock += m.seconds;
    landings += m.kind == TipMoveKind::Land;
  }
  const json doc = {{"format", "nanoplan-moves/1"},
                    {"units", scene.units},
                    {"execution_s", t.total_s},
                    {"push_s", t.push_s},
                    {"travel_s", t.travel_s},
                    {"landings_s", t.landings_s},
                    {"landings", landings},
                    {"reapproaches", t.reapproaches},
                    {"moves", list}};
  return doc.dump(1) + "\n";
}

std::string write_moves_csv(const std::vector<Step>& steps, const std::vector<TipMove>& moves) {
  std::string out = "step,object,kind,x0,y0,x1,y1,seconds,start_s\n";
  double clock = 0;
  char buf[256];
  for (const TipMove& m : moves) {
    std::snprintf(buf, sizeof buf, ",%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", to_string(m.kind),
                  m.from.x, m.from.y, m.to.x, m.to.y, m.seconds, clock);
    // The object id is the plan's, written as CSV quotes it when it holds a comma or a quote.
    std::string id = steps[static_cast<size_t>(m.step)].object;
    if (id.find_first_of(",\"\n") != std::string::npos) {
      std::string q = "\"";
      for (char c : id) q += c == '"' ? std::string("\"\"") : std::string(1, c);
      id = q + "\"";
    }
    out += std::to_string(m.step) + "," + id + buf;
    clock += m.seconds;
  }
  return out;
}

}  // namespace nanoplan::io
