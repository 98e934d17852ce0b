#include <beyond/core/error.hpp>
#include <beyond/core/json_util.hpp>
#include <beyond/scene/name_patterns.hpp>

#include <beyond_name_patterns_data.hpp>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>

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

std::string lower_ascii(std::string s) {
  for (char& c : s)
    if (ascii_upper(static_cast<unsigned char>(c))) c = static_cast<char>(c - 'A' + 'a');
  return s;
}

/// IFC GUIDs are 22 characters of 0-9 A-Z a-z _ $.
bool is_ifc_guid(const std::string& s) {
  if (s.size() != 22) return false;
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

/// Words joined by `sep`.
std::string join(const std::vector<std::string>& words, const char* sep) {
  std::string out;
  for (size_t i = 0; i < words.size(); ++i) {
    if (i) out += sep;
    out += words[i];
  }
  return out;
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
  if (rest.size() >= 23 && rest[rest.size() - 23] == '_' &&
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
  unsigned char prev = 0;
  for (const char ch : element) {
    const auto c = static_cast<unsigned char>(ch);
    const bool letter = c >= 0x80 || ascii_alnum(c);
    if (!letter) {
      flush();
    } else {
      if (ascii_upper(c) && ascii_lower(prev)) flush();
      cur += ch;
    }
    prev = c;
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
      if (key == "ifc_class" || key == "word" || key == "contains") {
        ++ons;
        rule.on = key == "ifc_class" ? Rule::On::IfcClass
                  : key == "word"    ? Rule::On::Word
                                     : Rule::On::Contains;
        const std::string text = r[key].as_string();
        if (text.empty()) r[key].fail("is empty");
        rule.text = rule.on == Rule::On::IfcClass ? lower_ascii(text) : fold_name(text);
        rule.written = text;
      } else if (key != "kind" && key != "category" && key != "why") {
        r[key].fail(
            "unknown key (expected one of: ifc_class, word, contains, kind, category, why)");
      }
    }
    if (ons != 1) r.fail("needs exactly one of ifc_class, word, contains");
    rule.kind = r.has("kind") ? parse_kind(r["kind"]) : NameKind::Object;
    if (rule.kind == NameKind::Object) {
      if (!r.has("category")) r.fail("an object rule needs a category");
      rule.category = r["category"].as_string();
      if (rule.category.empty()) r["category"].fail("is empty");
    } else if (r.has("category")) {
      r["category"].fail("only an object rule has a category");
    }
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

NamePatternTable NamePatternTable::then(const NamePatternTable& fallback) const {
  NamePatternTable t = *this;
  t.rules_.insert(t.rules_.end(), fallback.rules_.begin(), fallback.rules_.end());
  return t;
}

NameMatch NamePatternTable::classify(const std::string& node_name) const {
  const NodeName parts = parse_node_name(node_name);
  const std::string cls = lower_ascii(parts.ifc_class);
  const std::vector<std::string> words = name_words(parts.element);
  const std::string spaced = join(words, " "), packed = join(words, "");
  for (const Rule& r : rules_) {
    bool hit = false;
    const char* on = "";
    switch (r.on) {
      case Rule::On::IfcClass:
        hit = !cls.empty() && cls == r.text;
        on = "ifc_class";
        break;
      case Rule::On::Word:
        hit = std::find(words.begin(), words.end(), r.text) != words.end();
        on = "word";
        break;
      case Rule::On::Contains: {
        std::string unspaced = r.text;
        unspaced.erase(std::remove(unspaced.begin(), unspaced.end(), ' '), unspaced.end());
        hit =
            spaced.find(r.text) != std::string::npos || packed.find(unspaced) != std::string::npos;
        on = "contains";
        break;
      }
    }
    if (hit)
      return {r.kind, r.category, std::string(on) + " \"" + r.written + "\" (" + r.source + ")"};
  }
  return {};
}

std::vector<NamedElement> objects_from_names(Scene& scene,
                                             const std::vector<std::string>& element_names,
                                             const std::vector<int32_t>& triangle_element,
                                             const NamePatternTable& table) {
  if (triangle_element.size() != scene.triangles.size())
    throw UsageError("objects_from_names: " + std::to_string(triangle_element.size()) +
                     " element indices for " + std::to_string(scene.triangles.size()) +
                     " triangles");
  std::vector<NamedElement> elements;
  std::vector<int> slot(element_names.size(), -1);  // element index -> position in `elements`
  scene.objects.clear();
  scene.triangle_object.assign(scene.triangles.size(), 0);
  int next_id = 1;
  for (size_t t = 0; t < triangle_element.size(); ++t) {
    const int32_t e = triangle_element[t];
    if (e < 0 || static_cast<size_t>(e) >= element_names.size())
      throw UsageError("objects_from_names: triangle " + std::to_string(t) +
                       " has no element name");
    if (slot[static_cast<size_t>(e)] < 0) {
      slot[static_cast<size_t>(e)] = static_cast<int>(elements.size());
      NamedElement el;
      el.node = element_names[static_cast<size_t>(e)];
      el.match = table.classify(el.node);
      if (el.match.kind == NameKind::Object) {
        el.object_id = next_id++;
        SceneObject o;
        o.id = el.object_id;
        o.category = el.match.category;
        o.name = el.node;
        scene.objects.push_back(std::move(o));
      }
      elements.push_back(std::move(el));
    }
    NamedElement& el = elements[static_cast<size_t>(slot[static_cast<size_t>(e)])];
    ++el.triangles;
    scene.triangle_object[t] = el.object_id;
  }
  scene.recompute_object_boxes();
  return elements;
}

}  // namespace beyond
