#include <beyond/core/error.hpp>
#include <beyond/core/table.hpp>
#include <beyond/report/thresholds.hpp>

#include <cmath>
#include <set>

namespace beyond {

namespace {

bool is_count(const std::string& m) {
  return m == "episodes" || m == "valid" || m == "invalid" || m == "successes";
}

bool matches(const std::string& pattern, const std::string& value) {
  return pattern == "*" ? value != kAll : pattern == value;
}

std::optional<double> value_of(const Group& g, const Threshold& t) {
  if (t.metric == "episodes") return g.episodes;
  if (t.metric == "valid") return g.valid;
  if (t.metric == "invalid") return g.invalid;
  if (t.metric == "successes") return g.successes;
  const SubsetStats& s = t.subset == "successful" ? g.successful : g.all;
  return s.at(find_metric(t.metric)->name).mean;
}

std::string bound_text(const Threshold& t) {
  std::string s;
  if (t.min) s += ">= " + fmt(*t.min, 4);
  if (t.max) s += std::string(s.empty() ? "" : ", ") + "<= " + fmt(*t.max, 4);
  return s;
}

}  // namespace

std::vector<Threshold> thresholds_from_json(const json& j, const std::string& source) {
  if (!j.is_array()) throw InputError(source, "", "a thresholds file is a JSON list of objects");
  std::vector<Threshold> out;
  for (size_t i = 0; i < j.size(); ++i) {
    const json& e = j[i];
    const std::string where = "[" + std::to_string(i) + "]";
    if (!e.is_object()) throw InputError(source, where, "not an object");
    Threshold t;
    t.source = source + ": " + where;
    for (auto it = e.begin(); it != e.end(); ++it) {
      const std::string& k = it.key();
      const std::string field = where + "." + k;
      if (k == "pipeline" || k == "scene" || k == "set" || k == "class" || k == "metric" ||
          k == "subset") {
        if (!it->is_string() || it->get<std::string>().empty())
          throw InputError(source, field, "must be a non-empty string");
        const std::string v = it->get<std::string>();
        if (k == "pipeline") t.pipeline = v;
        if (k == "scene") t.scene = v;
        if (k == "set") t.set = v;
        if (k == "class") t.category = v;
        if (k == "metric") t.metric = v;
        if (k == "subset") t.subset = v;
      } else if (k == "min" || k == "max") {
        if (!it->is_number() || !std::isfinite(it->get<double>()))
          throw InputError(source, field, "must be a finite number");
        (k == "min" ? t.min : t.max) = it->get<double>();
      } else if (k == "description" || k == "comment") {
        continue;
      } else {
        throw InputError(source, field,
                         "unknown key (pipeline, scene, set, class, metric, subset, min, max)");
      }
    }
    if (t.metric.empty()) throw InputError(source, where + ".metric", "missing");
    if (!is_count(t.metric) && find_metric(t.metric) == nullptr) {
      std::string names;
      for (const auto& m : metric_infos()) names += m.name + ", ";
      throw InputError(
          source, where + ".metric",
          "unknown metric \"" + t.metric + "\" (" + names + "episodes, valid, invalid, successes)");
    }
    if (t.subset != "all" && t.subset != "successful")
      throw InputError(source, where + ".subset", "must be \"all\" or \"successful\"");
    if (!t.min && !t.max) throw InputError(source, where, "needs \"min\" or \"max\"");
    if (t.min && t.max && *t.min > *t.max) throw InputError(source, where, "min > max");
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<Threshold> read_thresholds(const fs::path& file) {
  return thresholds_from_json(read_json(file), file.string());
}

ThresholdReport check_thresholds(const Aggregate& a, const std::vector<Threshold>& thresholds) {
  ThresholdReport rep;
  for (const Threshold& t : thresholds) {
    size_t matched = 0;
    for (const auto& [key, g] : a.groups) {
      if (!matches(t.pipeline, key.pipeline) || !matches(t.scene, key.scene) ||
          !matches(t.set, key.set) || !matches(t.category, key.category))
        continue;
      ++matched;
      ThresholdResult r;
      r.threshold = &t;
      r.group = key;
      r.value = value_of(g, t);
      if (!r.value) {
        r.pass = false;
        r.note = t.metric == "fto" ? "target never seen" : "no valid episodes";
      } else if (t.min && *r.value < *t.min) {
        r.note = "below min";
      } else if (t.max && *r.value > *t.max) {
        r.note = "above max";
      } else {
        r.pass = true;
      }
      if (!r.pass) ++rep.failed;
      rep.results.push_back(std::move(r));
    }
    if (matched == 0)
      throw InputError(t.source, "",
                       "threshold matches no data (pipeline \"" + t.pipeline + "\", scene \"" +
                           t.scene + "\", set \"" + t.set + "\", class \"" + t.category +
                           "\"); a threshold without data is not a pass");
  }
  return rep;
}

TableDoc ThresholdReport::table() const {
  TableDoc d;
  d.name = "thresholds";
  d.title = "Threshold checks";
  d.note = std::to_string(results.size() - static_cast<size_t>(failed)) + " passed, " +
           std::to_string(failed) + " failed.";
  Table t;
  t.header = {"pipeline", "scene", "set", "class", "metric", "subset", "bound", "value", "verdict"};
  t.keys = {"pipeline", "scene", "set", "class", "metric", "subset", "bound", "value", "verdict"};
  t.align = "llllllrrl";
  for (const auto& r : results) {
    const Threshold& th = *r.threshold;
    const bool count = is_count(th.metric);
    const MetricInfo* m = count ? nullptr : find_metric(th.metric);
    t.rows.push_back(
        {TableCell::str(r.group.pipeline), TableCell::str(r.group.scene),
         TableCell::str(r.group.set), TableCell::str(r.group.category),
         TableCell::str(m ? m->name : th.metric), TableCell::str(th.subset),
         TableCell::str(bound_text(th)), TableCell::num(r.value, count ? 0 : 4),
         TableCell::str(r.pass ? "pass" : "FAIL" + (r.note.empty() ? "" : " (" + r.note + ")"))});
  }
  d.tables.push_back(std::move(t));
  return d;
}

}  // namespace beyond
