// The JavaScript a report embeds, included by the assembler at build time (.incbin) rather
// than as a C++ literal: three.min.js is 850 kB, beyond what -Wpedantic lets a string
// literal be, and a byte-array source of it would be 5 MB to compile.
#include "report/embedded_js.hpp"

#define CFPLAN_INCBIN(name, path)                       \
  asm(".section .rodata\n"                              \
      ".global " #name "_begin\n"                       \
      ".balign 16\n" #name "_begin:\n"                  \
      ".incbin \"" path "\"\n"                          \
      ".global " #name "_end\n" #name "_end:\n"         \
      ".byte 0\n"                                       \
      ".previous\n")

CFPLAN_INCBIN(cfplan_three_js, CFPLAN_THREE_JS_PATH);
CFPLAN_INCBIN(cfplan_report_page_js, CFPLAN_REPORT_PAGE_JS_PATH);

extern "C" const char cfplan_three_js_begin[];
extern "C" const char cfplan_three_js_end[];
extern "C" const char cfplan_report_page_js_begin[];
extern "C" const char cfplan_report_page_js_end[];

namespace cfplan::report {

std::string_view threeJs() { return {cfplan_three_js_begin, static_cast<std::size_t>(cfplan_three_js_end - cfplan_three_js_begin)}; }

std::string_view reportPageJs() {
  return {cfplan_report_page_js_begin, static_cast<std::size_t>(cfplan_report_page_js_end - cfplan_report_page_js_begin)};
}

}  // namespace cfplan::report
