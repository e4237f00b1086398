#include "sonarvision/eval/arff.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "sonarvision/core/atomic_file.h"
#include "sonarvision/core/error.h"

namespace sv {
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::string Trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

/// A line reader that knows where it is.
class Lines {
 public:
  Lines(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}
  bool Next(std::string* line) {
    if (pos_ >= text_.size()) return false;
    std::size_t e = text_.find('\n', pos_);
    if (e == std::string_view::npos) e = text_.size();
    *line = std::string(text_.substr(pos_, e - pos_));
    if (!line->empty() && line->back() == '\r') line->pop_back();
    pos_ = e + 1;
    ++number_;
    return true;
  }
  [[noreturn]] void Fail(const std::string& msg) const {
    throw InputError(file_ + ":" + std::to_string(number_) + ": " + msg);
  }
  const std::string& file() const { return file_; }

 private:
  std::string_view text_;
  std::string file_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

/// Splits on commas outside quotes; strips quotes (and backslash escapes inside them).
std::vector<std::string> SplitValues(const std::string& line, const Lines& L,
                                     std::vector<bool>* quoted = nullptr) {
  std::vector<std::string> out;
  std::string cur;
  char q = 0;
  bool was_quoted = false;
  std::size_t quoted_len = 0;  // length of the value when its closing quote was met
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q) {
      if (c == '\\' && i + 1 < line.size()) {
        cur += line[++i];
      } else if (c == q) {
        q = 0;
        quoted_len = cur.size();
      } else {
        cur += c;
      }
      continue;
    }
    if (c == '\'' || c == '"') {
      if (Trim(cur).empty()) cur.clear();  // blanks before an opening quote
      q = c;
      was_quoted = true;
      continue;
    }
    if (c == ',') {
      if (was_quoted) cur.resize(quoted_len);  // blanks after the closing quote
      out.push_back(was_quoted ? cur : Trim(cur));
      if (quoted) quoted->push_back(was_quoted);
      cur.clear();
      was_quoted = false;
      continue;
    }
    if (c == '%') break;  // a comment runs to the end of the line
    cur += c;
  }
  if (q) L.Fail("unterminated quote");
  if (was_quoted) cur.resize(quoted_len);
  out.push_back(was_quoted ? cur : Trim(cur));
  if (quoted) quoted->push_back(was_quoted);
  return out;
}

bool ParseNumber(const std::string& s, double* v) {
  if (s.empty()) return false;
  const char* b = s.data();
  const char* e = b + s.size();
  if (*b == '+') ++b;
  const auto r = std::from_chars(b, e, *v);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(*v);
}

/// Reads a possibly quoted token from the front of s.
std::string TakeToken(std::string& s, const Lines& L) {
  s = Trim(s);
  if (s.empty()) return "";
  std::string tok;
  if (s[0] == '\'' || s[0] == '"') {
    const char q = s[0];
    std::size_t i = 1;
    for (; i < s.size() && s[i] != q; ++i) {
      if (s[i] == '\\' && i + 1 < s.size()) ++i;
      tok += s[i];
    }
    if (i >= s.size()) L.Fail("unterminated quote");
    s = s.substr(i + 1);
    return tok;
  }
  std::size_t i = 0;
  while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i])) && s[i] != '{') ++i;
  tok = s.substr(0, i);
  s = s.substr(i);
  return tok;
}

// The header of an ARFF file as it is read: the attributes so far, with each nominal
// attribute's value index (empty for a numeric one).
struct ArffHeader {
  Dataset* d = nullptr;
  std::vector<std::map<std::string, int>> index;
  bool relation = false, data = false;
};

// The type part of an @attribute line: {v1, v2, ...} or a type name.
void ParseAttributeType(std::string rest, const Lines& L, Attribute* a, ArffHeader* h) {
  rest = Trim(rest);
  if (!rest.empty() && rest[0] == '{') {
    const std::size_t close = rest.rfind('}');
    if (close == std::string::npos) L.Fail("attribute '" + a->name + "': missing '}'");
    a->nominal = true;
    std::map<std::string, int> idx;
    for (const std::string& v : SplitValues(rest.substr(1, close - 1), L)) {
      if (v.empty()) L.Fail("attribute '" + a->name + "': empty nominal value");
      if (idx.count(v)) L.Fail("attribute '" + a->name + "': duplicate value '" + v + "'");
      idx[v] = a->NumValues();
      a->values.push_back(v);
    }
    h->index.push_back(idx);
    return;
  }
  const std::string type = Lower(TakeToken(rest, L));
  if (type == "numeric" || type == "real" || type == "integer") {
    h->index.emplace_back();
  } else if (type == "string" || type == "date" || type == "relational") {
    L.Fail("attribute '" + a->name + "': type " + type + " is not supported");
  } else {
    L.Fail("attribute '" + a->name + "': unknown type '" + type + "'");
  }
}

void ParseAttribute(std::string rest, const Lines& L, ArffHeader* h) {
  if (!h->relation) L.Fail("@attribute before @relation");
  Attribute a;
  a.name = TakeToken(rest, L);
  if (a.name.empty()) L.Fail("@attribute needs a name");
  for (const auto& other : h->d->attributes) {
    if (other.name == a.name) L.Fail("duplicate attribute name '" + a.name + "'");
  }
  ParseAttributeType(rest, L, &a, h);
  h->d->attributes.push_back(a);
}

// One (trimmed, non-empty) line before @data, @data included.
void ParseHeaderLine(const std::string& t, const Lines& L, ArffHeader* h) {
  if (t[0] != '@') L.Fail("expected @relation, @attribute or @data");
  std::string rest = t;
  const std::string kw = Lower(TakeToken(rest, L));
  if (kw == "@relation") {
    h->d->relation = TakeToken(rest, L);
    h->relation = true;
  } else if (kw == "@attribute") {
    ParseAttribute(rest, L, h);
  } else if (kw == "@data") {
    if (h->d->attributes.empty()) L.Fail("@data before any @attribute");
    h->data = true;
  } else {
    L.Fail("unknown keyword '" + kw + "'");
  }
}

// An instance weight, a trailing {w}: removed from *row_text and returned (1 without one).
double TakeInstanceWeight(std::string* row_text, const Lines& L) {
  double weight = 1.0;
  if (const std::size_t brace = row_text->rfind('{'); brace != std::string::npos) {
    const std::size_t close = row_text->find('}', brace);
    const std::string before = Trim(row_text->substr(0, brace));
    if (close != std::string::npos && !before.empty() && before.back() == ',') {
      if (!ParseNumber(Trim(row_text->substr(brace + 1, close - brace - 1)), &weight) ||
          weight < 0) {
        L.Fail("bad instance weight");
      }
      *row_text = before.substr(0, before.size() - 1);
    }
  }
  return weight;
}

// One (trimmed, non-empty) line after @data: a row added to the data set.
void ParseDataRow(const std::string& t, const Lines& L, const ArffHeader& h) {
  Dataset& d = *h.d;
  if (t[0] == '{') L.Fail("sparse rows are not supported");
  std::string row_text = t;
  const double weight = TakeInstanceWeight(&row_text, L);
  std::vector<bool> quoted;
  const std::vector<std::string> vals = SplitValues(row_text, L, &quoted);
  if (vals.size() != d.attributes.size()) {
    L.Fail("expected " + std::to_string(d.attributes.size()) + " values, got " +
           std::to_string(vals.size()));
  }
  std::vector<double> row(vals.size());
  for (std::size_t i = 0; i < vals.size(); ++i) {
    const Attribute& a = d.attributes[i];
    if (vals[i] == "?" && !quoted[i]) {
      row[i] = Dataset::Missing();
    } else if (a.nominal) {
      const auto it = h.index[i].find(vals[i]);
      if (it == h.index[i].end()) {
        L.Fail("attribute '" + a.name + "': '" + vals[i] + "' is not one of its values");
      }
      row[i] = it->second;
    } else if (!ParseNumber(vals[i], &row[i])) {
      L.Fail("attribute '" + a.name + "': '" + vals[i] + "' is not a number");
    }
  }
  d.Add(row, weight);
}

}  // namespace

Dataset ParseArff(std::string_view text, const std::string& filename) {
  Lines L(text, filename);
  Dataset d;
  ArffHeader h;
  h.d = &d;
  std::string line;
  while (L.Next(&line)) {
    const std::string t = Trim(line);
    if (t.empty() || t[0] == '%') continue;
    if (h.data) {
      ParseDataRow(t, L, h);
    } else {
      ParseHeaderLine(t, L, &h);
    }
  }
  if (!h.data) throw InputError(filename + ": no @data section");
  d.class_index = static_cast<int>(d.attributes.size()) - 1;
  return d;
}

Dataset ParseCsv(std::string_view text, const std::string& filename) {
  Lines L(text, filename);
  std::string line;
  std::vector<std::string> names;
  while (L.Next(&line)) {
    if (!Trim(line).empty()) {
      names = SplitValues(line, L);
      break;
    }
  }
  if (names.empty()) throw InputError(filename + ": empty CSV file (no header)");
  // The header names the attributes: as in ARFF, each has a name of its own.
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (Trim(names[c]).empty()) L.Fail("column " + std::to_string(c + 1) + ": empty name");
    if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(c), names[c]) !=
        names.begin() + static_cast<std::ptrdiff_t>(c))
      L.Fail("column " + std::to_string(c + 1) + ": duplicate name '" + names[c] + "'");
  }
  std::vector<std::vector<std::string>> cells;
  while (L.Next(&line)) {
    if (Trim(line).empty()) continue;
    auto v = SplitValues(line, L);
    if (v.size() != names.size()) {
      L.Fail("expected " + std::to_string(names.size()) + " values, got " +
             std::to_string(v.size()));
    }
    cells.push_back(std::move(v));
  }
  Dataset d;
  d.relation = std::filesystem::path(filename).stem().string();
  for (std::size_t c = 0; c < names.size(); ++c) {
    Attribute a;
    a.name = names[c];
    double tmp;
    for (const auto& r : cells) {
      if (r[c] != "?" && !r[c].empty() && !ParseNumber(r[c], &tmp)) a.nominal = true;
    }
    if (a.nominal) {
      for (const auto& r : cells) {
        if (r[c] == "?" || r[c].empty()) continue;
        if (std::find(a.values.begin(), a.values.end(), r[c]) == a.values.end())
          a.values.push_back(r[c]);
      }
    }
    d.attributes.push_back(a);
  }
  for (const auto& r : cells) {
    std::vector<double> row(names.size());
    for (std::size_t c = 0; c < names.size(); ++c) {
      const Attribute& a = d.attributes[c];
      if (r[c] == "?" || r[c].empty()) {
        row[c] = Dataset::Missing();
      } else if (a.nominal) {
        row[c] = static_cast<double>(std::find(a.values.begin(), a.values.end(), r[c]) -
                                     a.values.begin());
      } else {
        ParseNumber(r[c], &row[c]);
      }
    }
    d.Add(row);
  }
  d.class_index = static_cast<int>(d.attributes.size()) - 1;
  return d;
}

Dataset ReadDataset(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open data file");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string ext = Lower(path.extension().string());
  if (ext == ".csv") return ParseCsv(ss.str(), path.string());
  return ParseArff(ss.str(), path.string());
}

namespace {
std::string Quote(const std::string& s) {
  bool plain = !s.empty();
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == ',' || c == '\'' || c == '"' ||
        c == '{' || c == '}' || c == '%' || c == '\\') {
      plain = false;
    }
  }
  if (plain && s != "?") return s;
  std::string out = "'";
  for (char c : s) {
    if (c == '\'' || c == '\\') out += '\\';
    out += c;
  }
  return out + "'";
}
std::string Num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
}  // namespace

std::string ToArff(const Dataset& d) {
  std::ostringstream o;
  o << "@relation " << Quote(d.relation.empty() ? "data" : d.relation) << "\n\n";
  for (const Attribute& a : d.attributes) {
    o << "@attribute " << Quote(a.name) << " ";
    if (a.nominal) {
      o << "{";
      for (std::size_t i = 0; i < a.values.size(); ++i) o << (i ? "," : "") << Quote(a.values[i]);
      o << "}\n";
    } else {
      o << "numeric\n";
    }
  }
  o << "\n@data\n";
  for (std::size_t r = 0; r < d.rows.size(); ++r) {
    for (std::size_t i = 0; i < d.attributes.size(); ++i) {
      if (i) o << ",";
      const double v = d.rows[r][i];
      if (Dataset::IsMissing(v)) {
        o << "?";
      } else if (d.attributes[i].nominal) {
        o << Quote(d.attributes[i].values[static_cast<std::size_t>(v)]);
      } else {
        o << Num(v);
      }
    }
    if (r < d.weights.size() && d.weights[r] != 1.0) o << ",{" << Num(d.weights[r]) << "}";
    o << "\n";
  }
  return o.str();
}

void WriteArff(const Dataset& d, const std::filesystem::path& path) {
  WriteFileAtomic(path, ToArff(d));
}

}  // namespace sv
