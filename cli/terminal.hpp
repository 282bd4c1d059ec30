#pragma once
// What the summary may assume about where it goes (cli/ only): a terminal gets colour and
// shortened lists, a pipe or file gets plain text. Every summary line, either way, stays
// within kMaxLineChars: long lists are wrapped onto indented continuation lines.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace cfplan::cli {

/// Where stdout goes. runMain fills it from isatty(1), NO_COLOR and TERM; tests set it.
struct Terminal {
  bool tty = false;     ///< stdout is a terminal: lists longer than kMaxListLines are shortened
  bool colour = false;  ///< verdicts in colour: a terminal, NO_COLOR unset (any value counts) and TERM not "dumb"
};

/// stdout's terminal as the environment says (no-color.org: NO_COLOR set to anything, even
/// empty, turns colour off).
Terminal detectTerminal();

/// No summary line is longer than this (lists wrap at kWrapChars, shorter still).
inline constexpr std::size_t kMaxLineChars = 200;
inline constexpr std::size_t kWrapChars = 100;
/// On a terminal a list that would take more lines than this is cut after them, with a
/// pointer to --json, which keeps everything.
inline constexpr std::size_t kMaxListLines = 4;

/// `label` followed by the items separated by `separator`, wrapped so that no line exceeds
/// kWrapChars (an item longer than that gets a line of its own, cut at kMaxLineChars);
/// continuation lines are indented to the width of `label`. On a terminal, a list longer
/// than kMaxListLines lines ends with "... N <noun> in all, see --json". No final newline.
std::string listLines(const std::string& label, const std::vector<std::string>& items, const Terminal& terminal,
                      std::string_view noun = "items", std::string_view separator = " ");

/// A sentence after its label, wrapped at word boundaries like a list (never shortened:
/// prose cut short would say something else). No final newline.
/// Continuation lines are indented to the label's width, and by at least 4 spaces (so that a
/// continuation never looks like a table row, which starts with 2).
std::string wrapText(const std::string& label, const std::string& text);

/// A verdict or status word in its colour on a colour terminal: green for feasible /
/// satisfied / tracked / valid, red for infeasible / violated / lost / crashed / error,
/// yellow for indeterminate; anything else, or no colour, as it is.
std::string paintStatus(std::string_view word, const Terminal& terminal);

/// A message as printed on stderr, one prefix per line: a line that already carries its
/// severity ("file:12:3: error: ...", "INPUT: OUTPUT: file:4: warning: ...") and an indented
/// continuation line are printed as they are, any other line gets "cfplan: SEVERITY: ".
/// (The double "cfplan: error: file:3:1: error: ..." came from prefixing a mission's
/// diagnostics, which name their place and severity already.) Ends with a newline.
std::string stderrText(const std::string& message, std::string_view severity);
inline std::string errorText(const std::string& message) { return stderrText(message, "error"); }
inline std::string warningText(const std::string& message) { return stderrText(message, "warning"); }

}  // namespace cfplan::cli
