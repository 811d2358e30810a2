// SPDX-License-Identifier: Apache-2.0
// Scenarios, worlds and robots by name: `driftlab run office_global`, and in
// a config `world: office`, `robot: pioneer3dx`. A name (letters, digits,
// '_' and '-': no path, no extension) is looked for, in order, in the naming
// config's folder (the current folder for a command line's argument), in
// each folder of DRIFTLAB_PATH (colon-separated), and in the data driftlab
// ships: share/driftlab beside an installed driftlab, else the source tree
// it was built from. In the config's folder as NAME.EXT, then KIND/NAME.EXT;
// in the others as KIND/NAME.EXT (scenarios/office_global.yaml,
// worlds/office.yaml, robots/pioneer3dx.urdf), the layout driftlab ships.
// Anything else is a path, as before.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace driftlab {

enum class DataKind { kScenario, kWorld, kRobot };

// "scenario", "world", "robot"; "scenarios", "worlds", "robots" (the folders).
const char* data_kind_name(DataKind kind);
const char* data_kind_folder(DataKind kind);

// Whether `text` is a name rather than a path.
bool is_data_name(const std::string& text);

// The folders searched, in order, for a name met in a config in `config_folder`.
std::vector<std::string> data_search_folders(const std::string& config_folder);

// The file `name` resolves to, or empty when it resolves nowhere.
std::string find_data_file(DataKind kind, const std::string& name, const std::string& config_folder);

// Why `name` resolved nowhere: the folders looked in, and a near name if one is there.
std::string data_not_found(DataKind kind, const std::string& name, const std::string& config_folder);

// A command line's argument: the file it names where one is there, else the
// file a name resolves to (from the current folder); a ConfigError naming
// the places looked in when it resolves nowhere.
std::string argument_file(DataKind kind, const std::string& path_or_name);

// Every name of this kind in DRIFTLAB_PATH's folders and driftlab's own,
// sorted, each with its file (the first folder that holds it wins, as in
// find_data_file): what is installed, wherever a config sits.
std::vector<std::pair<std::string, std::string>> list_data(DataKind kind);

}  // namespace driftlab
