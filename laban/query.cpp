#include "laban/query.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "motion/text_scan.h"

namespace mw {
namespace {

using P = BodyPart;

struct Token {
  enum Kind { Word, Colon, And, Then, End } kind;
  std::string text;
  int column;  // 1-based
};

Error query_error(int column, const std::string& what) { return parse_error("query", 1, column, what); }

bool word_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '_' || c == '-' || c == '*';
}

Result<std::vector<Token>> tokenize(std::string_view text) {
  std::vector<Token> tokens;
  size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    const int column = static_cast<int>(i) + 1;
    if (std::isspace(static_cast<unsigned char>(c)) != 0) {
      ++i;
    } else if (c == ':') {
      tokens.push_back({Token::Colon, ":", column});
      ++i;
    } else if (c == '&') {
      tokens.push_back({Token::And, "&", column});
      i += (i + 1 < text.size() && text[i + 1] == '&') ? 2 : 1;
    } else if (word_char(c)) {
      size_t end = i;
      while (end < text.size() && word_char(text[end])) ++end;
      std::string word(text.substr(i, end - i));
      const std::string lower = to_lower_ascii(word);
      tokens.push_back({lower == "then" ? Token::Then : Token::Word, lower, column});
      i = end;
    } else {
      return query_error(column, std::string("unexpected character '") + c + "'");
    }
  }
  tokens.push_back({Token::End, "", static_cast<int>(text.size()) + 1});
  return tokens;
}

std::optional<std::vector<BodyPart>> parts_named(const std::string& name) {
  if (auto part = parse_body_part(name); part && body_part_name(*part) == name) return std::vector<BodyPart>{*part};
  struct Group {
    std::string_view name;
    std::vector<BodyPart> parts;
  };
  static const std::vector<Group> groups = {
      {"arm.left", {P::ArmUpperLeft, P::ArmLowerLeft}},
      {"arm.right", {P::ArmUpperRight, P::ArmLowerRight}},
      {"arm", {P::ArmUpperLeft, P::ArmLowerLeft, P::ArmUpperRight, P::ArmLowerRight}},
      {"leg.left", {P::LegUpperLeft, P::LegLowerLeft}},
      {"leg.right", {P::LegUpperRight, P::LegLowerRight}},
      {"leg", {P::LegUpperLeft, P::LegLowerLeft, P::LegUpperRight, P::LegLowerRight}},
      {"support", {P::SupportLeft, P::SupportRight}},
      {"body", {P::BodyLeft, P::BodyRight}},
  };
  for (const Group& group : groups) {
    if (group.name == name) return group.parts;
  }
  return std::nullopt;
}

std::string known_parts() {
  std::string out = "arm, arm.left, arm.right, leg, leg.left, leg.right, support, body";
  for (BodyPart part : all_body_parts()) out += ", " + std::string(body_part_name(part));
  return out;
}

template <class E, class Name>
std::string known(int count, Name name) {
  std::string out;
  for (int i = 0; i < count; ++i) out += (i > 0 ? ", " : "") + std::string(name(static_cast<E>(i)));
  return out;
}

class Parser {
 public:
  explicit Parser(std::vector<Token> tokens) : tokens_(std::move(tokens)) {}

  Result<Query> parse(std::string_view text) {
    Query query;
    query.text = std::string(text);
    if (peek().kind == Token::End) return query_error(peek().column, "empty query: expected PART:DIRECTION[:LEVEL]");
    while (true) {
      std::vector<QueryTerm> step;
      while (true) {
        Result<QueryTerm> term = parse_term();
        if (!term) return term.error();
        step.push_back(std::move(*term));
        if (peek().kind != Token::And) break;
        next();
      }
      query.steps.push_back(std::move(step));
      if (peek().kind == Token::Then) {
        next();
        continue;
      }
      if (peek().kind == Token::End) break;
      return query_error(peek().column, "expected '&', 'then' or the end of the query, got '" + peek().text + "'");
    }
    return query;
  }

 private:
  const Token& peek() const { return tokens_[position_]; }
  const Token& next() { return tokens_[position_++]; }

  Result<QueryTerm> parse_term() {
    const Token& part = next();
    if (part.kind != Token::Word) {
      return query_error(part.column,
                         "expected a body part, got " +
                             (part.kind == Token::End ? std::string("the end of the query") : "'" + part.text + "'"));
    }
    QueryTerm term;
    term.column = part.column;
    term.text = part.text;
    const auto parts = parts_named(part.text);
    if (!parts)
      return query_error(part.column, "unknown body part '" + part.text + "' (expected " + known_parts() + ")");
    term.parts = *parts;
    if (peek().kind != Token::Colon) {
      return query_error(peek().column, "expected ':' and a direction after '" + part.text + "'");
    }
    next();
    const Token& direction = next();
    if (direction.kind != Token::Word) {
      return query_error(direction.column, "expected a direction after '" + part.text + ":'");
    }
    term.text += ":" + direction.text;
    if (direction.text != "*") {
      const Result<Direction> parsed = parse_direction(direction.text);
      if (parsed) term.direction = *parsed;
      if (!parsed) {
        return query_error(direction.column, "unknown direction '" + direction.text + "' (expected " +
                                                 known<Direction>(kDirectionCount, direction_name) + " or *)");
      }
    }
    if (peek().kind == Token::Colon) {
      next();
      const Token& level = next();
      if (level.kind != Token::Word) return query_error(level.column, "expected a level after ':'");
      term.text += ":" + level.text;
      if (level.text != "*") {
        const Result<Level> parsed = parse_level(level.text);
        if (parsed) term.level = *parsed;
        if (!parsed) {
          return query_error(level.column, "unknown level '" + level.text + "' (expected high, middle, low or *)");
        }
      }
    }
    return term;
  }

  std::vector<Token> tokens_;
  size_t position_ = 0;
};

struct Interval {
  double begin, end;
};

// Sorted, disjoint union.
std::vector<Interval> unite(std::vector<Interval> intervals) {
  std::sort(intervals.begin(), intervals.end(), [](const Interval& a, const Interval& b) { return a.begin < b.begin; });
  std::vector<Interval> out;
  for (const Interval& i : intervals) {
    if (!out.empty() && i.begin <= out.back().end + 1e-9) {
      out.back().end = std::max(out.back().end, i.end);
    } else {
      out.push_back(i);
    }
  }
  return out;
}

std::vector<Interval> intersect(const std::vector<Interval>& a, const std::vector<Interval>& b) {
  std::vector<Interval> out;
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const double begin = std::max(a[i].begin, b[j].begin), end = std::min(a[i].end, b[j].end);
    if (end - begin > 1e-9) out.push_back({begin, end});
    (a[i].end < b[j].end ? i : j)++;
  }
  return out;
}

std::vector<Interval> term_intervals(const QueryTerm& term, const Score& score) {
  std::vector<Interval> out;
  for (const Symbol& symbol : score.symbols) {
    if (std::find(term.parts.begin(), term.parts.end(), symbol.part) == term.parts.end()) continue;
    if (term.direction && symbol.direction != *term.direction) continue;
    if (term.level && symbol.level != *term.level) continue;
    out.push_back({symbol.start_s, symbol.end_s()});
  }
  return unite(std::move(out));
}

}  // namespace

Result<Query> parse_query(std::string_view text) {
  Result<std::vector<Token>> tokens = tokenize(text);
  if (!tokens) return tokens.error();
  return Parser(std::move(*tokens)).parse(text);
}

std::vector<QueryMatch> match_query(const Query& query, const Score& score, const LabanQueryOptions& options) {
  // A partial match: where it began, the last step's interval, the gaps so far.
  struct Partial {
    double begin, last_begin, last_end, end, gap;
  };
  std::vector<Partial> partials;
  for (size_t s = 0; s < query.steps.size(); ++s) {
    std::vector<Interval> step;
    for (size_t t = 0; t < query.steps[s].size(); ++t) {
      const std::vector<Interval> intervals = term_intervals(query.steps[s][t], score);
      step = t == 0 ? intervals : intersect(step, intervals);
    }
    std::vector<Partial> extended;
    if (s == 0) {
      for (const Interval& i : step) extended.push_back({i.begin, i.begin, i.end, i.end, 0.0});
    } else {
      for (const Partial& p : partials) {
        for (const Interval& i : step) {
          // The next step starts after the previous one started, and no later than `within` after it ended.
          if (i.begin <= p.last_begin + 1e-9 || i.begin > p.last_end + options.within_s + 1e-9) continue;
          extended.push_back(
              {p.begin, i.begin, i.end, std::max(p.end, i.end), p.gap + std::max(0.0, i.begin - p.last_end)});
        }
      }
    }
    partials = std::move(extended);
    if (partials.empty()) break;
  }
  std::vector<QueryMatch> out;
  for (const Partial& p : partials) out.push_back({0, p.begin, p.end, p.gap});
  std::sort(out.begin(), out.end(), [](const QueryMatch& a, const QueryMatch& b) {
    return a.begin_s != b.begin_s ? a.begin_s < b.begin_s : a.end_s < b.end_s;
  });
  // The same span reached by different paths is one match (keep the smallest gap).
  std::vector<QueryMatch> unique;
  for (const QueryMatch& m : out) {
    if (!unique.empty() && std::abs(unique.back().begin_s - m.begin_s) < 1e-9 &&
        std::abs(unique.back().end_s - m.end_s) < 1e-9) {
      unique.back().gap_s = std::min(unique.back().gap_s, m.gap_s);
      continue;
    }
    unique.push_back(m);
  }
  return unique;
}

std::vector<QueryMatch> match_query(const Query& query, std::span<const Score* const> scores,
                                    const LabanQueryOptions& options) {
  std::vector<QueryMatch> out;
  for (size_t i = 0; i < scores.size(); ++i) {
    for (QueryMatch m : match_query(query, *scores[i], options)) {
      m.score = i;
      out.push_back(m);
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const QueryMatch& a, const QueryMatch& b) {
    if (a.gap_s != b.gap_s) return a.gap_s < b.gap_s;
    const double da = a.end_s - a.begin_s, db = b.end_s - b.begin_s;
    if (da != db) return da > db;
    if (a.score != b.score) return a.score < b.score;
    return a.begin_s < b.begin_s;
  });
  return out;
}

std::vector<QueryMatch> match_query(const Query& query, std::span<const Score> scores,
                                    const LabanQueryOptions& options) {
  std::vector<const Score*> pointers;
  for (const Score& score : scores) pointers.push_back(&score);
  return match_query(query, std::span<const Score* const>(pointers), options);
}

}  // namespace mw
