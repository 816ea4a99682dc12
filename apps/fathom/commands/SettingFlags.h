#pragma once
// Command-line flags made from a settings table (render/RenderSettings.h): the names, help texts
// and checks are the table's, so the command line accepts and refuses what a document does.
// The texts are kept as given and applied after parsing, over the document's values.
#include <CLI/CLI.hpp>

#include <list>
#include <set>
#include <string>
#include <vector>

#include "fathom/settings/SettingTable.h"

namespace fathom::app {

template <class T>
class SettingFlags {
 public:
  // Adds every flag of `table` to `command`, or only those named in `only`.
  SettingFlags(CLI::App& command, const SettingTable<T>& table, const std::set<std::string>& only = {}) {
    for (auto& flag : table.flags()) {
      if (!only.empty() && !only.count(flag.name)) continue;
      Given& given = flags_.emplace_back(Given{std::move(flag), {}, false});
      if (given.flag.takesValue) command.add_option("--" + given.flag.name, given.texts, given.flag.help)->type_name("VALUE");
      else command.add_flag("--" + given.flag.name, given.set, given.flag.help);
    }
  }
  SettingFlags(const SettingFlags&) = delete;
  SettingFlags& operator=(const SettingFlags&) = delete;

  // Applies the flags given, in the table's order; a flag given twice keeps its last value, or
  // for lists (--iso 1 --iso 2) means the whole list.
  void apply(T& value) const {
    for (const Given& given : flags_) {
      if (!given.flag.takesValue) {
        if (given.set) given.flag.apply(value, "");
        continue;
      }
      if (given.texts.empty()) continue;
      if (!given.flag.joiner) {
        given.flag.apply(value, given.texts.back());
        continue;
      }
      std::string joined;
      for (const std::string& text : given.texts) joined += (joined.empty() ? "" : std::string(1, given.flag.joiner)) + text;
      given.flag.apply(value, joined);
    }
  }

 private:
  struct Given {
    typename SettingTable<T>::Flag flag;
    std::vector<std::string> texts;
    bool set;
  };
  std::list<Given> flags_;  // stable addresses: CLI11 writes into them
};

}  // namespace fathom::app
