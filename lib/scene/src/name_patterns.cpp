#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/core/text.hpp>
#include <beyond/scene/name_patterns.hpp>

#include <beyond_name_patterns_data.hpp>

#include <algorithm>
#include <cctype>
#include <optional>
#include <tuple>

namespace beyond {

const char* to_string(NameKind kind) {
  switch (kind) {
    case NameKind::Object:
      return "object";
    case NameKind::Structure:
      return "structure";
    case NameKind::Door:
      return "door";
    case NameKind::Ignore:
      return "ignore";
    case NameKind::Unmatched:
      return "unmatched";
  }
  return "unmatched";
}

namespace {

bool ascii_alnum(unsigned char c) {
  return c < 0x80 && std::isalnum(c);
}
bool ascii_lower(unsigned char c) {
  return c >= 'a' && c <= 'z';
}
bool ascii_upper(unsigned char c) {
  return c >= 'A' && c <= 'Z';
}

/// IFC GUIDs are 22 characters of 0-9 A-Z a-z _ $, the first 0-3 (it carries two bits).
bool is_ifc_guid(const std::string& s) {
  if (s.size() != 22 || s[0] < '0' || s[0] > '3') return false;
  return std::all_of(s.begin(), s.end(), [](char ch) {
    const auto c = static_cast<unsigned char>(ch);
    return ascii_alnum(c) || c == '_' || c == '$';
  });
}

/// The folded spelling of the Latin-1 letter U+00C0 + i (i in [0, 64)), or nullptr to keep it
/// (the signs x and ÷, and thorn).
const char* fold_latin1(unsigned i) {
  static const char* const table[64] = {
      // U+00C0..U+00CF: À Á Â Ã Ä Å Æ Ç È É Ê Ë Ì Í Î Ï
      "a", "a", "a", "a", "ae", "a", "ae", "c", "e", "e", "e", "e", "i", "i", "i", "i",
      // U+00D0..U+00DF: Ð Ñ Ò Ó Ô Õ Ö × Ø Ù Ú Û Ü Ý Þ ß
      "d", "n", "o", "o", "o", "o", "oe", nullptr, "oe", "u", "u", "u", "ue", "y", nullptr, "ss",
      // U+00E0..U+00EF: à á â ã ä å æ ç è é ê ë ì í î ï
      "a", "a", "a", "a", "ae", "a", "ae", "c", "e", "e", "e", "e", "i", "i", "i", "i",
      // U+00F0..U+00FF: ð ñ ò ó ô õ ö ÷ ø ù ú û ü ý þ ÿ
      "d", "n", "o", "o", "o", "o", "oe", nullptr, "oe", "u", "u", "u", "ue", "y", nullptr, "y"};
  return i < 64 ? table[i] : nullptr;
}

NameKind parse_kind(const JsonField& f) {
  const std::string k = f.as_string();
  if (k == "object") return NameKind::Object;
  if (k == "structure") return NameKind::Structure;
  if (k == "door") return NameKind::Door;
  if (k == "ignore") return NameKind::Ignore;
  f.fail("unknown kind \"" + k + "\" (expected object, structure, door or ignore)");
}

}  // namespace

NodeName parse_node_name(const std::string& name) {
  NodeName out;
  std::string rest = name;
  const size_t us = name.find('_');
  const std::string head = name.substr(0, us);
  const bool ifc = head.size() > 3 && head.compare(0, 3, "Ifc") == 0 &&
                   ascii_upper(static_cast<unsigned char>(head[3])) &&
                   std::all_of(head.begin(), head.end(),
                               [](char c) { return ascii_alnum(static_cast<unsigned char>(c)); });
  if (ifc) {
    out.ifc_class = head;
    rest = us == std::string::npos ? std::string() : name.substr(us + 1);
  }
  // A trailing _<GUID>; the GUID alphabet has '_' in it, so it is the last 22 characters.
  if (ifc && rest.size() >= 23 && rest[rest.size() - 23] == '_' &&
      is_ifc_guid(rest.substr(rest.size() - 22)))
    rest.resize(rest.size() - 23);
  else if (ifc && is_ifc_guid(rest))
    rest.clear();
  out.element = rest;
  return out;
}

std::string fold_name(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      out += static_cast<char>(ascii_upper(c) ? c - 'A' + 'a' : c);
      continue;
    }
    // Two-byte UTF-8 for U+00C0..U+00FF: 0xC3 then 0x80..0xBF.
    if (c == 0xC3 && i + 1 < text.size()) {
      const auto c2 = static_cast<unsigned char>(text[i + 1]);
      const char* f = c2 >= 0x80 && c2 <= 0xBF ? fold_latin1(c2 - 0x80u) : nullptr;
      if (f) {
        out += f;
        ++i;
        continue;
      }
    }
    out += static_cast<char>(c);
  }
  return out;
}

std::vector<std::string> name_words(const std::string& element) {
  std::vector<std::string> words;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) words.push_back(fold_name(cur));
    cur.clear();
  };
  enum class Last { None, Lower, Upper, Digit } last = Last::None;
  const size_t n = element.size();
  for (size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(element[i]);
    const auto next = [&](size_t k) {
      return i + k < n ? static_cast<unsigned char>(element[i + k]) : 0;
    };
    // Separators outside ASCII: no-break space, x and ÷, and U+2000..U+206F (dashes, ellipsis).
    size_t sep = 0;
    if ((c == 0xC2 && next(1) == 0xA0) || (c == 0xC3 && (next(1) == 0x97 || next(1) == 0xB7)))
      sep = 2;
    else if (c == 0xE2 && (next(1) == 0x80 || next(1) == 0x81))
      sep = 3;
    if (sep || (c < 0x80 && !ascii_alnum(c))) {
      flush();
      last = Last::None;
      i += sep ? sep - 1 : 0;
      continue;
    }
    const Last kind = c >= 0x80 || ascii_lower(c) ? Last::Lower  // accented letters: lower case
                      : ascii_upper(c)            ? Last::Upper
                                                  : Last::Digit;
    // A word ends where lower case turns upper, and between letters and digits.
    if ((kind == Last::Upper && last == Last::Lower) ||
        ((kind == Last::Digit) != (last == Last::Digit) && last != Last::None))
      flush();
    cur += static_cast<char>(c);
    last = kind;
  }
  flush();
  return words;
}

bool is_anonymous_node_name(const std::string& name) {
  if (name == "IfcMappedItem" || (!name.empty() && name[0] == '$')) return true;
  return std::all_of(name.begin(), name.end(), [](char c) { return c == '.' || c == ' '; });
}

// --- the table ---------------------------------------------------------------------------------

NamePatternTable NamePatternTable::from_json(const json& j, const std::string& source) {
  const JsonField root(j, source);
  if (!j.is_object()) root.fail("expected an object");
  for (const auto& [key, value] : j.items()) {
    (void)value;
    if (key != "format" && key != "description" && key != "rules")
      root[key].fail("unknown key (expected one of: format, description, rules)");
  }
  const std::string format = root["format"].as_string();
  if (format != "beyond-name-patterns/1")
    root["format"].fail("\"" + format + "\" is not beyond-name-patterns/1");
  const JsonField rules = root["rules"];
  if (!rules.value().is_array()) rules.fail("expected a list of rules");
  NamePatternTable t;
  for (size_t i = 0; i < rules.size(); ++i) {
    const JsonField r = rules[i];
    if (!r.value().is_object()) r.fail("expected an object");
    Rule rule;
    rule.source = source;
    int ons = 0;
    for (const auto& [key, value] : r.value().items()) {
      (void)value;
      if (key == "ifc_class" || key == "word" || key == "suffix" || key == "contains") {
        ++ons;
        rule.on = key == "ifc_class" ? Rule::On::IfcClass
                  : key == "word"    ? Rule::On::Word
                  : key == "suffix"  ? Rule::On::Suffix
                                     : Rule::On::Contains;
        const std::string text = r[key].as_string();
        rule.written = text;
        if (rule.on == Rule::On::IfcClass) {
          rule.text = lower_ascii(text);
        } else {
          // Folded like names: a rule's words must be words of a name.
          const std::vector<std::string> w = name_words(text);
          if (rule.on != Rule::On::Contains && w.size() > 1)
            r[key].fail("\"" + text + "\" is " + std::to_string(w.size()) +
                        " words (a word or suffix rule matches one word; use contains)");
          for (const std::string& part : w) rule.text += part;
        }
        if (rule.text.empty()) r[key].fail("is empty");
      } else if (key != "kind" && key != "category" && key != "why" && key != "fallback") {
        r[key].fail(
            "unknown key (expected one of: ifc_class, word, suffix, contains, kind, category, "
            "fallback, why)");
      }
    }
    if (ons != 1) r.fail("needs exactly one of ifc_class, word, suffix, contains");
    rule.kind = r.has("kind") ? parse_kind(r["kind"]) : NameKind::Object;
    if (rule.kind == NameKind::Object) {
      if (!r.has("category")) r.fail("an object rule needs a category");
      rule.category = r["category"].as_string();
      if (rule.category.empty()) r["category"].fail("is empty");
    } else if (r.has("category")) {
      r["category"].fail("only an object rule has a category");
    }
    if (r.has("fallback")) {
      if (rule.on != Rule::On::IfcClass) r["fallback"].fail("only an ifc_class rule is a fallback");
      rule.fallback = r["fallback"].as_bool();
    }
    if (r.has("why")) (void)r["why"].as_string();
    t.rules_.push_back(std::move(rule));
  }
  return t;
}

NamePatternTable NamePatternTable::from_json_file(const fs::path& path) {
  return from_json(read_json(path), path.string());
}

const NamePatternTable& NamePatternTable::builtin() {
  static const NamePatternTable t =
      from_json(json::parse(detail::kBuiltinNamePatterns), "builtin name patterns");
  return t;
}

NamePatternTable NamePatternTable::user_then_builtin(const fs::path& file) {
  return file.empty() ? builtin() : from_json_file(file).then(builtin());
}

NamePatternTable NamePatternTable::then(const NamePatternTable& fallback) const {
  NamePatternTable t = *this;
  t.rules_.insert(t.rules_.end(), fallback.rules_.begin(), fallback.rules_.end());
  return t;
}

NameMatch NamePatternTable::classify(const std::string& node_name) const {
  const NodeName parts = parse_node_name(node_name);
  const std::string cls = lower_ascii(parts.ifc_class);
  const std::vector<std::string> words = name_words(parts.element);
  auto described = [](const Rule& r) {
    static const char* const on[] = {"ifc_class", "word", "suffix", "contains"};
    return NameMatch{
        r.kind, r.category,
        std::string(on[static_cast<int>(r.on)]) + " \"" + r.written + "\" (" + r.source + ")"};
  };
  for (const Rule& r : rules_)  // tier 1
    if (r.on == Rule::On::IfcClass && !r.fallback && !cls.empty() && cls == r.text)
      return described(r);

  // Tier 2: where a rule's latest match ends, as (word index, end within the word), and its length.
  using End = std::tuple<int, size_t, size_t>;
  auto latest_end = [&](const Rule& r) -> std::optional<End> {
    std::optional<End> best;
    const size_t len = r.text.size();
    for (size_t k = 0; k < words.size(); ++k) {
      const std::string& w = words[k];
      std::optional<End> here;
      if (r.on == Rule::On::Word && w == r.text) here = End(static_cast<int>(k), w.size(), len);
      if (r.on == Rule::On::Suffix) {
        // The end of this word, or of whole words run together ending with it (Kuehl + Schrank).
        std::string run = w;
        for (size_t first = k; first > 0 && run.size() < len;) run = words[--first] + run;
        if (run.size() >= len && run.compare(run.size() - len, len, r.text) == 0)
          here = End(static_cast<int>(k), w.size(), len);
      }
      if (r.on == Rule::On::Contains) {
        const size_t at = w.rfind(r.text);
        if (at != std::string::npos) here = End(static_cast<int>(k), at + len, len);
        // Whole consecutive words run together, ending with this one.
        std::string run = w;
        for (size_t first = k; first > 0 && run.size() < len;) {
          --first;
          run = words[first] + run;
          if (run == r.text) here = End(static_cast<int>(k), w.size(), len);
        }
      }
      if (here) best = here;
    }
    return best;
  };
  const Rule* winner = nullptr;
  End winner_end{-1, 0, 0};
  for (const Rule& r : rules_) {
    if (r.on == Rule::On::IfcClass) continue;
    const std::optional<End> e = latest_end(r);
    if (e && (!winner || *e > winner_end)) {  // ties keep the earlier rule
      winner = &r;
      winner_end = *e;
    }
  }
  if (winner) return described(*winner);

  for (const Rule& r : rules_)  // tier 3
    if (r.on == Rule::On::IfcClass && r.fallback && !cls.empty() && cls == r.text)
      return described(r);
  return {};
}

std::vector<NamedElement> objects_from_names(Scene& scene,
                                             const std::vector<std::string>& element_names,
                                             const std::vector<int32_t>& element_parent,
                                             const std::vector<int32_t>& triangle_element,
                                             const NamePatternTable& table,
                                             std::vector<NameKind>* triangle_kind) {
  const size_t n = element_names.size();
  if (triangle_element.size() != scene.triangles.size())
    throw UsageError("objects_from_names: " + std::to_string(triangle_element.size()) +
                     " element indices for " + std::to_string(scene.triangles.size()) +
                     " triangles");
  if (!element_parent.empty() && element_parent.size() != n)
    throw UsageError("objects_from_names: " + std::to_string(element_parent.size()) +
                     " parents for " + std::to_string(n) + " elements");
  // Each element's own match, and the element that decides it: itself, or for an unmatched one
  // its nearest ancestor that is an Object.
  std::vector<NameMatch> own(n);
  std::vector<char> done(n, 0);
  auto match_of = [&](size_t e) -> const NameMatch& {
    if (!done[e]) {
      own[e] = table.classify(element_names[e]);
      done[e] = 1;
    }
    return own[e];
  };
  auto decider = [&](size_t e) {
    if (match_of(e).kind != NameKind::Unmatched || element_parent.empty()) return e;
    size_t steps = 0;
    for (int32_t p = element_parent[e]; p >= 0 && steps <= n;
         p = element_parent[static_cast<size_t>(p)], ++steps) {
      if (static_cast<size_t>(p) >= n)
        throw UsageError("objects_from_names: element " + std::to_string(e) + " has a bad parent");
      if (match_of(static_cast<size_t>(p)).kind == NameKind::Object) return static_cast<size_t>(p);
    }
    return e;
  };

  std::vector<NamedElement> elements;
  std::vector<int> slot(n, -1);       // element -> position in `elements`
  std::vector<int> object_of(n, -1);  // deciding element -> object id
  scene.objects.clear();
  scene.triangle_object.assign(scene.triangles.size(), 0);
  if (triangle_kind) triangle_kind->assign(scene.triangles.size(), NameKind::Unmatched);
  int next_id = 1;
  for (size_t t = 0; t < triangle_element.size(); ++t) {
    const int32_t e = triangle_element[t];
    if (e < 0 || static_cast<size_t>(e) >= n)
      throw UsageError("objects_from_names: triangle " + std::to_string(t) +
                       " has no element name");
    const auto ue = static_cast<size_t>(e);
    if (slot[ue] < 0) {
      slot[ue] = static_cast<int>(elements.size());
      NamedElement el;
      el.node = element_names[ue];
      const size_t d = decider(ue);
      el.match = match_of(d);
      if (d != ue) el.from_ancestor = element_names[d];
      if (el.match.kind == NameKind::Object) {
        if (object_of[d] < 0) {
          object_of[d] = next_id++;
          SceneObject o;
          o.id = object_of[d];
          o.category = el.match.category;
          o.name = element_names[d];
          scene.objects.push_back(std::move(o));
        }
        el.object_id = object_of[d];
      }
      elements.push_back(std::move(el));
    }
    NamedElement& el = elements[static_cast<size_t>(slot[ue])];
    ++el.triangles;
    scene.triangle_object[t] = el.object_id;
    if (triangle_kind) (*triangle_kind)[t] = el.match.kind;
  }
  scene.recompute_object_boxes();
  return elements;
}

}  // namespace beyond
