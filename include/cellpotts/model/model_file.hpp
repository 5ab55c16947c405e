// Model files: a tissue model (model/tissue.hpp) and its outputs written as data — TOML, or
// CompuCell3D's XML (CC3DML) for the XML-only models — read, checked and written back resolved.
//
//   [model]        name, conventions ("compucell3d" | "artistoo": the neighbour-order defaults)
//   [potts]        dimensions, boundaries, temperature, copy_order, sampler, steps, anneal, seed
//   [[cell_types]] name, frozen, volume = {target, lambda}, surface = {target, lambda}, connected
//   [contact]      order, energies = [["Medium", "A", 16], ...]
//   [surface]      order
//   [[initializers]] kind = "blob" | "uniform" | "pif", and the kind's keys
//   [output]       record_every, frame_every, checkpoint_every
//
// Every key is declared by the piece that owns it (tissue_type::parameters, blob_spec::…,
// model_outputs::parameters) and checked against its declaration; an unknown key, a value of the
// wrong kind or out of range, a type that is not declared is an io::config_error naming the
// file, the line and the key. CompuCell3D's XML is read with CompuCell3D's semantics (its
// defaults, its names); an element or attribute we do not support is refused with its name and
// line, never ignored — except the plugins that only track (CenterOfMass, NeighborTracker,
// PixelTracker, BoundaryPixelTracker, VolumeTracker, SurfaceTracker, SimpleVolumeTracker): they
// change no dynamics, and cellpotts keeps those quantities anyway.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "cellpotts/core/parameters.hpp"
#include "cellpotts/model/tissue.hpp"

namespace cellpotts::model {

/// What a model run writes, and how often.
struct model_outputs {
  std::uint64_t record_every = 100;      ///< a row of cells.csv per cell and of contacts.csv
  std::uint64_t frame_every = 0;         ///< PNG + VTI frames (0: the final state only)
  std::uint64_t checkpoint_every = 1000;  ///< 0: never
  std::vector<std::string> cell_columns{"volume", "centre"};  ///< cells.csv after mcs, cell, type
  std::vector<std::string> cell_types;   ///< the types cells.csv follows (empty: every type)

  static constexpr std::string_view column_choices =
      "volume|surface|centre|target_volume|lambda_volume|target_surface|lambda_surface|chemotaxis_lambda|neighbours|medium_contact";
  static constexpr std::array<parameter_info, 5> parameters{{
      {"record_every", parameter_kind::integer, 1, 1e12, "100", "MCS", "a row per cell in cells.csv, and one in contacts.csv", "", ""},
      {"frame_every", parameter_kind::integer, 0, 1e12, "0", "MCS", "PNG and VTI frames (0: the final state only)", "", ""},
      {"checkpoint_every", parameter_kind::integer, 0, 1e12, "1000", "MCS", "checkpoint for --resume (0: never)", "", ""},
      {"cell_columns", parameter_kind::texts, 0, 0, "[\"volume\", \"centre\"]", "",
       "cells.csv's columns after mcs, cell, type (surface: CompuCell3D's SurfaceTracker count of the surface order; "
       "centre: x, y[, z] unwrapped; neighbours: distinct neighbour cells; "
       "medium_contact: face bonds with the medium; chemotaxis_lambda: the cell's own, nan: its type's)",
       "", "", column_choices},
      {"cell_types", parameter_kind::texts, 0, 0, "[]", "", "the types whose cells cells.csv records (empty: every type)", "", ""},
  }};
};

/// When a run ends before its steps (CompuCell3D: a steppable's stopSimulation()): checked
/// after the rules every `check_every` MCS; the run then ends as a completed one does (final
/// frame, tables closed), its summary's status naming the condition.
struct stop_spec {
  std::uint64_t max_cells = 0;  ///< stop once there are at least this many cells (0: no limit)
  std::uint64_t min_cells = 0;  ///< stop once there are fewer than this many (0: no limit)
  std::uint64_t check_every = 1;

  static constexpr std::array<parameter_info, 3> parameters{{
      {"max_cells", parameter_kind::integer, 0, 1e12, "0", "cells", "stop once the living cells reach this many (0: no limit)", "", ""},
      {"min_cells", parameter_kind::integer, 0, 1e12, "0", "cells", "stop once fewer cells than this are alive (0: no limit)", "", ""},
      {"check_every", parameter_kind::integer, 1, 1e12, "1", "MCS", "how often the conditions are checked", "", ""},
  }};
  /// The condition met by a model of `cells` living cells, or empty.
  [[nodiscard]] std::string met(std::size_t cells) const;
};

struct model_file {
  tissue_spec spec;
  model_outputs output;
  stop_spec stop;
  std::string conventions = "compucell3d";
};

/// True for a CompuCell3D XML file (.xml, .cc3dml) or a TOML file with a [model] table.
[[nodiscard]] bool is_model_file(const std::filesystem::path& path);

/// What a model file describes, by its `[model] kind`: "tissue", a tissue of the generic
/// pieces (the default, and every CompuCell3D XML file), or a model with its own schema that a
/// program provides (the command line's kinds: lib/cli/model_kinds.hpp). is_model_file(path)
/// must hold; a kind that is not a non-empty string is a config_error, and so is one neither
/// "tissue" nor in `known` (when `known` is given), naming the file, line and allowed kinds.
[[nodiscard]] std::string kind_of_model_file(const std::filesystem::path& path, const std::vector<std::string>& known = {});

/// Reads a model file (TOML or CompuCell3D XML, by its extension), applies `overrides`
/// ("potts.temperature=12", "cell_types.Condensing.volume.target=30", values in TOML syntax)
/// and checks everything. Paths in it (a PIF file) are relative to the file's folder.
[[nodiscard]] model_file read_model_file(const std::filesystem::path& path, const std::vector<std::string>& overrides = {});
/// A run folder's model.toml (what `cellpotts run --resume` rebuilds the run from): as
/// read_model_file, but a file written before potts.uniform_draws existed takes "serial", the
/// stream its run was started with.
[[nodiscard]] model_file read_run_model(const std::filesystem::path& path, std::vector<std::string> overrides = {});
[[nodiscard]] model_file parse_model_toml(std::string_view text, std::string_view source, const std::filesystem::path& folder,
                                          const std::vector<std::string>& overrides = {});
[[nodiscard]] model_file parse_cc3d_xml(std::string_view text, std::string_view source, const std::filesystem::path& folder);

/// The model as a TOML model file with every key (paths absolute): read back, the same model.
[[nodiscard]] std::string to_toml(const model_file& m);

/// Every key of a model file, piece by piece, with its default, allowed values, unit and the
/// CompuCell3D / Artistoo names.
[[nodiscard]] std::string describe_model_keys();

}  // namespace cellpotts::model
