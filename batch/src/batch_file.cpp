#include "safeplan/batch/batch_file.hpp"
#include "safeplan/base/input_file.hpp"
#include "safeplan/base/json.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "safeplan/base/yaml_reader.hpp"
#include "safeplan/ompl/birrt_star.hpp"
#include "safeplan/ompl/planning.hpp"
#include "safeplan/scenario/scenario.hpp"

namespace safeplan::batch {
namespace {

namespace fs = std::filesystem;

std::string readText(const std::string& path, const yaml::Field& field) {
  try {
    return readInputFile(path, "a file");
  } catch (const InputError& e) {
    field.fail(e.what());
  }
}

std::size_t readCount(const yaml::Field& f, long long min, long long max, const std::string& what) {
  const long long v = f.asInteger();
  if (v < min || v > max) f.fail("expected " + what + " from " + std::to_string(min) + " to " + std::to_string(max));
  return static_cast<std::size_t>(v);
}

double readPositive(const yaml::Field& f) {
  const double v = f.asDouble();
  if (!(v > 0)) f.fail("expected a positive number");
  return v;
}

// {uniform: [lo, hi]} or {offset: {uniform: [lo, hi]}}, with lo and hi of `size` numbers
// (scalars when size is 1).
Draw readDraw(const yaml::Field& f, std::size_t size, bool offset_only) {
  f.requireMap({"uniform", "offset"});
  if (f.has("uniform") == f.has("offset")) f.fail("expected {uniform: [lo, hi]} or {offset: {uniform: [lo, hi]}}");
  Draw d;
  yaml::Field u = f;
  if (f.has("offset")) {
    d.offset = true;
    u = f.at("offset");
    u.requireMap({"uniform"});
    if (!u.has("uniform")) u.fail("expected {uniform: [lo, hi]}");
  } else if (offset_only) {
    f.fail("expected {offset: {uniform: [lo, hi]}} (a shift of the file's value)");
  }
  const yaml::Field range = u.at("uniform");
  range.requireSequence();
  if (range.size() != 2) range.fail("expected [lo, hi]");
  d.lo.resize(static_cast<Eigen::Index>(size));
  d.hi.resize(static_cast<Eigen::Index>(size));
  for (std::size_t i = 0; i < 2; ++i) {
    const yaml::Field end = range.at(i);
    std::vector<double> v;
    if (size == 1) {
      v = {end.asDouble()};
    } else {
      v = end.asDoubles(size);
    }
    for (std::size_t j = 0; j < size; ++j) (i == 0 ? d.lo : d.hi)[static_cast<Eigen::Index>(j)] = v[j];
  }
  for (Eigen::Index j = 0; j < d.lo.size(); ++j) {
    if (d.lo[j] > d.hi[j]) range.fail("expected lo <= hi in every component");
  }
  return d;
}

// The sequence at root.k1.k2...; empty when absent (the scenario loader has checked the
// types already).
std::vector<YAML::Node> sequence(const YAML::Node& root, std::initializer_list<const char*> keys) {
  YAML::Node n = YAML::Clone(root);
  for (const char* k : keys) {
    if (!n.IsMap() || !n[k]) return {};
    n.reset(n[k]);
  }
  std::vector<YAML::Node> out;
  if (n.IsSequence()) {
    for (const auto& item : n) out.push_back(item);
  }
  return out;
}

// A name the library parses (parse(name, field), SettingError when unknown), its error at the
// field's line.
template <class Parse>
auto readNamed(const yaml::Field& f, Parse parse) {
  try {
    return parse(f.asString(), "");
  } catch (const SettingError& e) {
    f.fail(e.problem());
  }
}

Configuration readConfiguration(const yaml::Field& f) {
  f.requireMap({"name", "planner", "alpha", "disable", "range", "threads", "target_clearance", "target_awareness",
                "simulate", "shortening", "trajectory"});
  Configuration c;
  c.name = f.at("name").asString();
  if (c.name.empty() || c.name.find_first_of(" @;|\n\t") != std::string::npos) {
    f.at("name").fail("expected a name without spaces, '@', ';' or '|'");
  }
  if (f.has("planner")) {
    c.planner = f.at("planner").asString();
    const auto& names = plannerNames();
    if (std::find(names.begin(), names.end(), c.planner) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      f.at("planner").fail("unknown planner '" + c.planner + "' (expected one of " + list + ")");
    }
  }
  if (f.has("alpha")) {
    const auto a = f.at("alpha").asDoubles(2);
    if (a[0] < 0 || a[1] < 0 || std::abs(a[0] + a[1] - 1.0) > 1e-9) {
      f.at("alpha").fail("expected two non-negative weights that add up to 1");
    }
    c.alpha = std::array<double, 2>{a[0], a[1]};
  }
  if (f.has("disable")) {
    const yaml::Field d = f.at("disable");
    const auto& names = omplx::BiRRTStarFeatures::names();
    if (d.node.IsScalar()) {
      if (d.asString() != "all") d.fail("expected 'all' or a list of features");
      c.disable = names;
    } else {
      c.disable = d.asStrings();
      for (std::size_t i = 0; i < c.disable.size(); ++i) {
        if (std::find(names.begin(), names.end(), c.disable[i]) == names.end()) {
          std::string list;
          for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
          d.at(i).fail("unknown feature '" + c.disable[i] + "' (expected one of " + list + ")");
        }
      }
    }
    if (!c.disable.empty() && c.planner != "birrtstar") d.fail("features belong to birrtstar only");
  }
  if (f.has("range")) {
    c.range = f.at("range").asDouble();
    if (!allowedSteeringStep(*c.range)) f.at("range").fail(steeringStepExpected());
  }
  if (f.has("threads")) c.threads = static_cast<int>(readCount(f.at("threads"), 1, 256, "threads"));
  if (f.has("target_clearance")) c.target_clearance = f.at("target_clearance").asDouble();
  if (f.has("target_awareness")) c.target_awareness = f.at("target_awareness").asDouble();
  if (f.has("simulate")) c.simulate = f.at("simulate").asBool();
  if (f.has("shortening")) c.shortening = readNamed(f.at("shortening"), parseShortener);
  if (f.has("trajectory")) c.trajectory = readNamed(f.at("trajectory"), sim::parseTrajectoryKind);
  return c;
}

Variation readVariation(const yaml::Field& f, const std::vector<YAML::Node>& scenarios,
                        const std::vector<std::string>& labels) {
  Variation v;
  v.location = f.location();
  if (f.has("human") == f.has("obstacle")) f.fail("expected exactly one of 'human' or 'obstacle'");
  if (f.has("human")) {
    f.requireMap({"human", "feet", "heading", "time"});
    v.target = Variation::Target::Human;
    v.name = f.at("human").asString();
    if (f.has("feet")) v.feet = readDraw(f.at("feet"), 2, false);
    if (f.has("heading")) v.heading = readDraw(f.at("heading"), 1, false);
    if (f.has("time")) v.time = readDraw(f.at("time"), 1, true);
    if (!v.feet && !v.heading && !v.time) f.fail("expected at least one of feet, heading, time");
  } else {
    f.requireMap({"obstacle", "position"});
    v.target = Variation::Target::Obstacle;
    v.name = f.at("obstacle").asString();
    if (!f.has("position")) f.fail("expected 'position'");
    v.position = readDraw(f.at("position"), 3, false);
  }
  // Every scenario of the batch must have what is varied (a run cannot silently skip it),
  // and in a form the variation can change (variation.cpp applies it to the same nodes).
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    const YAML::Node& root = scenarios[s];
    bool found = false;
    if (v.target == Variation::Target::Human) {
      for (const auto& h : sequence(root, {"humans"})) {
        if (!h["name"] || h["name"].as<std::string>() != v.name) continue;
        found = true;
        if (h["parts"]) {
          f.at("human").fail("person '" + v.name + "' of scenario '" + labels[s] +
                             "' is given part by part; only parametric people can be varied");
        }
        if (v.time && !h["timeline"]) {
          f.at("time").fail("person '" + v.name + "' of scenario '" + labels[s] + "' has no timeline to shift");
        }
      }
    } else {
      for (const auto& o : sequence(root, {"obstacles"})) {
        if (!o["name"] || o["name"].as<std::string>() != v.name) continue;
        found = true;
      }
      for (const auto& b : sequence(root, {"simulation", "balloons"})) {
        if (b["balloon"].as<std::string>() != v.name && b["rod"].as<std::string>() != v.name) continue;
        // The balloon and its rod move together (variation.cpp); the rod stands on the
        // floor, so only horizontal moves keep the pair what the file describes.
        const Draw& d = *v.position;
        if (!d.offset || d.lo[2] != 0.0 || d.hi[2] != 0.0) {
          f.at("position").fail("'" + v.name + "' is part of a balloon on a rod: vary it by an offset in x and y only");
        }
      }
    }
    if (!found) {
      f.at(v.target == Variation::Target::Human ? "human" : "obstacle")
          .fail("scenario '" + labels[s] + "' has no " + (v.target == Variation::Target::Human ? "person" : "obstacle") +
                " named '" + v.name + "'");
    }
  }
  return v;
}

nlohmann::json drawJson(const std::optional<Draw>& d) {
  if (!d) return nullptr;
  nlohmann::json lo = nlohmann::json::array(), hi = nlohmann::json::array();
  for (Eigen::Index i = 0; i < d->lo.size(); ++i) {
    lo.push_back(d->lo[i]);
    hi.push_back(d->hi[i]);
  }
  return {{"uniform", {lo, hi}}, {"offset", d->offset}};
}

}  // namespace

RunKey BatchSpec::key(std::size_t run) const {
  // Configurations fastest, then scenarios, then samples (batch/README.md).
  const std::size_t i = run - 1;
  const std::size_t c_count = configurations.size(), s_count = scenarios.size();
  RunKey k;
  k.run = run;
  k.configuration = i % c_count;
  k.scenario = (i / c_count) % s_count;
  k.sample = i / (c_count * s_count) + 1;
  k.seed = seed + k.sample - 1;
  return k;
}

std::string BatchSpec::plannerName(std::size_t scenario, std::size_t configuration) const {
  const std::string& n = configurations.at(configuration).name;
  return scenarios.size() > 1 ? n + "@" + scenario_labels.at(scenario) : n;
}

nlohmann::json BatchSpec::resolved() const {
  using nlohmann::json;
  json j;
  j["name"] = name;
  j["scenarios"] = json::array();
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    j["scenarios"].push_back({{"path", scenarios[s]}, {"label", scenario_labels[s]}, {"text", scenario_texts[s]}});
  }
  j["runs"] = runs;
  j["seed"] = seed;
  j["budget"] = {{"time", time ? json(*time) : json(nullptr)}, {"iterations", iterations}};
  j["threads"] = threads;
  j["simulate"] = simulate;
  j["frames"] = nullptr;
  if (frames) j["frames"] = {{"samples", frames->samples}, {"fps", frames->fps}, {"size", {frames->width, frames->height}}};
  j["reference"] = reference ? json(*reference) : json(nullptr);
  j["timeout"] = timeout;
  j["configurations"] = json::array();
  for (const Configuration& c : configurations) {
    json cj = {{"name", c.name}, {"planner", c.planner}, {"disable", c.disable},
               {"threads", c.threads.value_or(threads)}};
    cj["alpha"] = c.alpha ? json(*c.alpha) : json(nullptr);
    cj["range"] = c.range ? json(*c.range) : json(nullptr);
    cj["target_clearance"] = c.target_clearance ? json(*c.target_clearance) : json(nullptr);
    cj["target_awareness"] = c.target_awareness ? json(*c.target_awareness) : json(nullptr);
    cj["simulate"] = c.simulate.value_or(simulate);
    cj["shortening"] = shortenerName(c.shortening);
    cj["trajectory"] = sim::trajectoryKindName(c.trajectory);
    j["configurations"].push_back(cj);
  }
  j["vary"] = json::array();
  for (const Variation& v : vary) {
    j["vary"].push_back({{"target", v.target == Variation::Target::Human ? "human" : "obstacle"},
                         {"name", v.name},
                         {"feet", drawJson(v.feet)},
                         {"heading", drawJson(v.heading)},
                         {"time", drawJson(v.time)},
                         {"position", drawJson(v.position)}});
  }
  return j;
}

std::string BatchSpec::hash() const {
  // FNV-1a, 64 bits, over the resolved batch: enough to tell two batch files apart (not a
  // defence against forgery, which is not the threat here).
  // The scenario files count by their content and label, not where they lie: shards run
  // from checkouts at different paths are one batch.
  nlohmann::json r = resolved();
  for (auto& sc : r["scenarios"]) sc.erase("path");
  const std::string text = jsonText(r);
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {

std::optional<Draw> drawFromJson(const nlohmann::json& j) {
  if (j.is_null()) return std::nullopt;
  Draw d;
  const auto lo = j.at("uniform").at(0).get<std::vector<double>>();
  const auto hi = j.at("uniform").at(1).get<std::vector<double>>();
  d.lo = Eigen::Map<const Eigen::VectorXd>(lo.data(), static_cast<Eigen::Index>(lo.size()));
  d.hi = Eigen::Map<const Eigen::VectorXd>(hi.data(), static_cast<Eigen::Index>(hi.size()));
  d.offset = j.at("offset").get<bool>();
  return d;
}

template <class T>
std::optional<T> optionalFromJson(const nlohmann::json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<T>();
}

}  // namespace

BatchSpec batchFromResolved(const nlohmann::json& j, const std::string& source) {
  try {
    BatchSpec b;
    b.source = source;
    b.name = j.at("name").get<std::string>();
    for (const auto& s : j.at("scenarios")) {
      b.scenarios.push_back(s.at("path").get<std::string>());
      b.scenario_labels.push_back(s.at("label").get<std::string>());
      b.scenario_texts.push_back(s.at("text").get<std::string>());
    }
    b.runs = j.at("runs").get<std::size_t>();
    b.seed = j.at("seed").get<std::uint64_t>();
    b.time = optionalFromJson<double>(j.at("budget").at("time"));
    b.iterations = j.at("budget").at("iterations").get<std::uint64_t>();
    b.threads = j.at("threads").get<int>();
    b.simulate = j.at("simulate").get<bool>();
    if (!j.at("frames").is_null()) {
      const auto& f = j.at("frames");
      b.frames = FrameSpec{f.at("samples").get<std::vector<std::size_t>>(), f.at("fps").get<double>(),
                           f.at("size").at(0).get<int>(), f.at("size").at(1).get<int>()};
    }
    b.reference = optionalFromJson<std::array<double, 2>>(j.at("reference"));
    b.timeout = j.at("timeout").get<double>();
    for (const auto& c : j.at("configurations")) {
      Configuration x;
      x.name = c.at("name").get<std::string>();
      x.planner = c.at("planner").get<std::string>();
      x.disable = c.at("disable").get<std::vector<std::string>>();
      x.threads = c.at("threads").get<int>();
      x.alpha = optionalFromJson<std::array<double, 2>>(c.at("alpha"));
      x.range = optionalFromJson<double>(c.at("range"));
      x.target_clearance = optionalFromJson<double>(c.at("target_clearance"));
      x.target_awareness = optionalFromJson<double>(c.at("target_awareness"));
      x.simulate = c.at("simulate").get<bool>();
      // A database made before issue 14 ran neither: its runs replay as they were made.
      x.shortening = parseShortener(c.value("shortening", std::string("none")), "shortening");
      x.trajectory = sim::parseTrajectoryKind(c.value("trajectory", std::string("rest-to-rest")), "trajectory");
      b.configurations.push_back(x);
    }
    for (const auto& v : j.at("vary")) {
      Variation x;
      x.target = v.at("target").get<std::string>() == "human" ? Variation::Target::Human : Variation::Target::Obstacle;
      x.name = v.at("name").get<std::string>();
      x.feet = drawFromJson(v.at("feet"));
      x.heading = drawFromJson(v.at("heading"));
      x.time = drawFromJson(v.at("time"));
      x.position = drawFromJson(v.at("position"));
      b.vary.push_back(x);
    }
    return b;
  } catch (const SettingError& e) {
    throw InputError(source, 0, "safeplan_batch.resolved", std::string("not a resolved batch: ") + e.what());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source, 0, "safeplan_batch.resolved", std::string("not a resolved batch: ") + e.what());
  }
}

BatchSpec loadBatchFile(const std::string& path) {
  BatchSpec b;
  b.source = path;
  b.text = readInputFile(path, "a batch file");
  const yaml::Field root = yaml::loadText(b.text, path);
  root.requireMap({"name", "scenarios", "runs", "seed", "budget", "threads", "simulate", "frames", "reference",
                   "timeout", "configurations", "vary"});
  b.name = root.at("name").asString();
  if (b.name.empty() || b.name.find_first_of(" \n\t") != std::string::npos) {
    root.at("name").fail("expected a name without spaces");
  }

  const yaml::Field list = root.at("scenarios");
  list.requireSequence();
  if (list.size() == 0) list.fail("expected at least one scenario");
  std::vector<YAML::Node> loaded;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const yaml::Field item = list.at(i);
    const fs::path rel(item.asString());
    const fs::path p = rel.is_absolute() ? rel : fs::path(path).parent_path() / rel;
    std::error_code ec;  // the overloads that throw would let a path too long for the system escape
    const std::string resolved = fs::absolute(p, ec).lexically_normal().string();
    if (ec || !fs::is_regular_file(resolved, ec)) {
      item.fail("scenario file '" + resolved + "' does not exist" + (ec ? " (" + ec.message() + ")" : std::string()));
    }
    // Read once; each scenario is checked here, so that a run never meets a broken file.
    const std::string text = readText(resolved, item);
    (void)parseScenario(text, resolved);
    loaded.push_back(yaml::loadText(text, resolved).node);
    std::string label = p.stem().string();
    for (const auto& other : b.scenario_labels) {
      if (other == label) item.fail("two scenarios share the file name '" + label + "'");
    }
    b.scenarios.push_back(resolved);
    b.scenario_labels.push_back(label);
    b.scenario_texts.push_back(text);
  }

  b.runs = readCount(root.at("runs"), 1, 1000000, "runs");
  if (root.has("seed")) b.seed = readCount(root.at("seed"), 0, (1ll << 62), "a seed");
  const yaml::Field budget = root.at("budget");
  budget.requireMap({"time", "iterations"});
  if (budget.has("time")) {
    b.time = budget.at("time").asDouble();
    if (!allowedPlanningTime(*b.time)) budget.at("time").fail(planningTimeExpected());
  }
  if (budget.has("iterations")) b.iterations = readCount(budget.at("iterations"), 1, (1ll << 40), "iterations");
  if (!b.time && b.iterations == 0) budget.fail("expected time, iterations or both");
  if (root.has("threads")) b.threads = static_cast<int>(readCount(root.at("threads"), 1, 256, "threads"));
  if (root.has("simulate")) b.simulate = root.at("simulate").asBool();
  if (root.has("frames")) {
    const yaml::Field f = root.at("frames");
    f.requireMap({"runs", "fps", "size"});
    FrameSpec fr;
    const yaml::Field samples = f.at("runs");
    samples.requireSequence();
    for (std::size_t i = 0; i < samples.size(); ++i) {
      fr.samples.push_back(readCount(samples.at(i), 1, static_cast<long long>(b.runs), "a sample number k"));
    }
    if (f.has("fps")) fr.fps = readPositive(f.at("fps"));
    if (f.has("size")) {
      const yaml::Field size = f.at("size");
      const std::string text = size.asString();
      int w = 0, h = 0;
      char x = 0, extra = 0;
      if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x' || w < 1 || h < 1 || w > 8192 ||
          h > 8192) {
        size.fail("expected WxH in pixels, each 1..8192, e.g. 320x240");
      }
      fr.width = w;
      fr.height = h;
    }
    b.frames = fr;
  }
  if (root.has("reference")) {
    const auto r = root.at("reference").asDoubles(2);
    if (r[0] < 0 || r[1] < 0) root.at("reference").fail("expected [weighted clearance >= 0 m, awareness >= 0 rad]");
    b.reference = std::array<double, 2>{r[0], r[1]};
  }
  // A run far beyond its budget is hung, not slow: 10 times the budget plus a margin for
  // loading and simulating (a simulation runs about 20 times faster than real time).
  b.timeout = 120.0 + 10.0 * b.time.value_or(10.0);
  if (root.has("timeout")) b.timeout = readPositive(root.at("timeout"));

  const yaml::Field configs = root.at("configurations");
  configs.requireSequence();
  if (configs.size() == 0) configs.fail("expected at least one configuration");
  for (std::size_t i = 0; i < configs.size(); ++i) {
    Configuration c = readConfiguration(configs.at(i));
    for (const auto& other : b.configurations) {
      if (other.name == c.name) configs.at(i).at("name").fail("duplicate configuration name '" + c.name + "'");
    }
    b.configurations.push_back(std::move(c));
  }
  if (b.frames && !b.frames->samples.empty()) {
    bool any = false;
    for (const Configuration& c : b.configurations) any = any || c.simulate.value_or(b.simulate);
    if (!any) root.at("frames").fail("frames need simulate: true (for the batch or a configuration)");
  }
  if (root.has("vary")) {
    const yaml::Field v = root.at("vary");
    v.requireSequence();
    for (std::size_t i = 0; i < v.size(); ++i) b.vary.push_back(readVariation(v.at(i), loaded, b.scenario_labels));
  }
  return b;
}

}  // namespace safeplan::batch
