// What `emu tune` prints and writes (tune.hpp): the text on stdout, the JSON of every figure
// (--json) and the fold table for docs/filters.md (--markdown). Nothing in them depends on the
// machine, the time or the number of threads: the same command gives the same bytes.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "tools/host/tune.hpp"

namespace emu::host {

std::string tune_text(const TuneResult& r);
nlohmann::ordered_json tune_json(const TuneResult& r);
// A paragraph naming the command (`command`, as typed), the fold table, and the choices'
// summary: ready to paste into docs/filters.md.
std::string tune_markdown(const TuneResult& r, const std::string& command);

}  // namespace emu::host
