// A tissue model as data: any model of one-compartment cells that the standard pieces make —
// a 2D or 3D lattice with its boundaries, cell types with CompuCell3D-style by-type defaults
// (volume and surface targets and λ, connectivity), a J table, the sweep (T, copy order,
// sampler), initialisers (blob, uniform box, PIF) — built from a tissue_spec (what a model file
// says, model/model_file.hpp), stepped by the driver (a run::Stepper), checkpointed in one call.
//
// By-type defaults follow CompuCell3D's plugins: VolumePlugin and SurfacePlugin "by type"
// (every cell of a type gets the type's target and λ), ConnectivityGlobal by type. adopt()
// gives them to a new label (initialisers call it for every cell they make; a rule that divides
// calls it for the daughter), and a cell's own values can then be changed (set_cell_volume…).
//
// The Hamiltonian is contact + volume + surface + connectivity, with the contact and surface
// neighbour orders chosen at run time from the combinations the peers use (contact 1–4 with
// surface 1; Artistoo's Moore everywhere: 2D 2/2, 3D 3/3); an unused term costs a table read per
// attempt. The same J table, volumes and seed give the same lattice, site for site, as the hand
// assembly of those pieces (tests/model/test_tissue.cpp checks it against make_cell_sorting).
//
// Compiled for 2D and 3D, with 16- and 32-bit labels, in lib/model/ (explicit instantiations:
// tissue.cpp the 16-bit ones, tissue_wide_labels.cpp the 32-bit ones; tissue_impl.hpp holds
// the code both compile). with_tissue_type() picks the one a spec needs.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "cellpotts/core/parameters.hpp"
#include "cellpotts/core/random.hpp"
#include "cellpotts/hamiltonian/activity_constraint.hpp"
#include "cellpotts/hamiltonian/chemotaxis.hpp"
#include "cellpotts/io/checkpoint.hpp"
#include "cellpotts/lattice/contacts.hpp"
#include "cellpotts/lattice/lattice.hpp"
#include "cellpotts/mc/metropolis.hpp"
#include "cellpotts/mc/samplers.hpp"
#include "cellpotts/mc/sweep_peers.hpp"
#include "cellpotts/model/life_cycle.hpp"


namespace cellpotts::model {

/// A cell type and the defaults every cell of it gets (λ = 0: that constraint is off).
struct tissue_type {
  std::string name;
  bool frozen = false;
  double target_volume = 0, lambda_volume = 0;
  double target_surface = 0, lambda_surface = 0;
  bool connected = false;
  double lambda_act = 0, max_act = 0;  ///< Artistoo's Act model (λ = 0: off)

  static constexpr std::array<parameter_info, 9> parameters{{
      {"name", parameter_kind::text, 0, 0, "", "", "the type's name (Medium is the medium, type 0)", "CellType@TypeName", ""},
      {"frozen", parameter_kind::flag, 0, 0, "false", "", "cells of this type never change", "CellType@Freeze", ""},
      {"volume.target", parameter_kind::real, 0, 1e9, "0", "sites", "target volume of every cell of the type",
       "Volume/VolumeEnergyParameters@TargetVolume", "V"},
      {"volume.lambda", parameter_kind::real, 0, 1e9, "0", "energy/site^2", "volume constraint strength (0: off)",
       "Volume/VolumeEnergyParameters@LambdaVolume", "LAMBDA_V"},
      {"surface.target", parameter_kind::real, 0, 1e9, "0", "bonds", "target surface (bonds to other labels, surface order)",
       "Surface/SurfaceEnergyParameters@TargetSurface", "P"},
      {"surface.lambda", parameter_kind::real, 0, 1e9, "0", "energy/bond^2", "surface constraint strength (0: off)",
       "Surface/SurfaceEnergyParameters@LambdaSurface", "LAMBDA_P"},
      {"connected", parameter_kind::flag, 0, 0, "false", "", "keep every cell of the type connected (a hard constraint)",
       "ConnectivityGlobal/Penalty Type", "CONNECTED"},
      {"act.lambda", parameter_kind::real, 0, 1e9, "0", "energy", "the Act model's strength (0: off; Moore neighbourhood)", "", "LAMBDA_ACT"},
      {"act.max", parameter_kind::real, 0, 1e9, "0", "MCS", "how long a site's activity lasts", "", "MAX_ACT"},
  }};
};

/// J between two types, by name ("Medium" or "medium" is type 0).
struct type_pair_energy {
  std::string a, b;
  double j = 0;
};

/// The keys the cube-laying initialisers share (CompuCell3D's Region children).
namespace cube_layout {
inline constexpr parameter_info width{"width", parameter_kind::integer, 1, 1e6, "5", "sites", "side of each cell's square or cube", "Region/Width", ""};
inline constexpr parameter_info gap{"gap", parameter_kind::integer, 0, 1e6, "0", "sites", "space between cells", "Region/Gap", ""};
inline constexpr parameter_info types{"types", parameter_kind::texts, 0, 0, "", "", "the types drawn (uniformly, one per cell)", "Region/Types", ""};
}  // namespace cube_layout

/// CompuCell3D's BlobInitializer region: cubes of side `width` on a grid of step width + gap
/// from the origin whose corner lies within `radius` of `centre`; each a cell of a type drawn
/// uniformly from `types`.
struct blob_spec {
  std::vector<double> centre;  ///< empty: the lattice's centre
  double radius = 0;
  int width = 5, gap = 0;
  std::vector<std::string> types;

  static constexpr std::array<parameter_info, 5> parameters{{
      {"centre", parameter_kind::reals, 0, 1e9, "the lattice's centre", "sites", "centre of the blob", "Region/Center", ""},
      {"radius", parameter_kind::real, 0, 1e9, "", "sites", "radius of the blob (> 0)", "Region/Radius", ""},
      cube_layout::width, cube_layout::gap, cube_layout::types,
  }};
};

/// CompuCell3D's UniformInitializer region: the box [box_min, box_max) filled with cubes.
struct uniform_spec {
  std::vector<int> box_min, box_max;
  int width = 5, gap = 0;
  std::vector<std::string> types;

  static constexpr std::array<parameter_info, 5> parameters{{
      {"box_min", parameter_kind::integers, 0, 1e9, "", "sites", "lowest corner of the box", "Region/BoxMin", ""},
      {"box_max", parameter_kind::integers, 0, 1e9, "", "sites", "highest corner of the box (exclusive)", "Region/BoxMax", ""},
      cube_layout::width, cube_layout::gap, cube_layout::types,
  }};
};

/// CompuCell3D's PIFInitializer: a Potts Initial File (io/pif.hpp); its types must be the model's.
struct pif_spec {
  std::string file;  ///< as resolved by the reader (relative to the model file)

  static constexpr std::array<parameter_info, 1> parameters{{
      {"file", parameter_kind::text, 0, 0, "", "", "the PIF file, relative to the model file", "PIFName", ""},
  }};
};

using initializer_spec = std::variant<blob_spec, uniform_spec, pif_spec>;

/// Growth (a CompuCell3D steppable's `cell.targetVolume += rate`): every `every` MCS each living
/// cell of `types` gets its target volume raised by rate · every.
struct growth_rule {
  std::vector<std::string> types;
  double rate = 0;  ///< sites per MCS
  std::uint64_t every = 1;

  static constexpr std::array<parameter_info, 3> parameters{{
      {"types", parameter_kind::texts, 0, 0, "", "", "the types that grow", "", ""},
      {"rate", parameter_kind::real, -1e6, 1e6, "", "sites/MCS", "target volume change per MCS (a target never goes below 0)", "", ""},
      {"every", parameter_kind::integer, 1, 1e12, "1", "MCS", "how often the rule runs", "Steppable@Frequency", ""},
  }};
};

/// Division (CompuCell3D's MitosisSteppable): every `every` MCS each living cell of `types` whose
/// volume is at least `volume` divides (tissue::divide: random / major / minor axis, the mother's
/// target halved and copied to the daughter); the cells are taken in label order, as they were
/// before the rule ran.
struct division_rule {
  std::vector<std::string> types;
  double volume = 0;
  division_axis axis = division_axis::random;
  std::uint64_t every = 1;

  static constexpr std::array<parameter_info, 4> parameters{{
      {"types", parameter_kind::texts, 0, 0, "", "", "the types that divide", "", ""},
      {"volume", parameter_kind::real, 2, 1e9, "", "sites", "a cell divides once its volume reaches this", "", ""},
      {"axis", parameter_kind::text, 0, 0, "random", "", "the division plane's orientation", "divideCellRandomOrientation|AlongMajorAxis|AlongMinorAxis",
       "", "random|major|minor"},
      {"every", parameter_kind::integer, 1, 1e12, "1", "MCS", "how often the rule runs", "Steppable@Frequency", ""},
  }};
};

/// Death (a CompuCell3D steppable's deleteCell): every `every` MCS each living cell of `types`
/// whose volume is below `volume_below`, or else — with `probability` > 0 — with that
/// probability, is removed (tissue::remove: its sites become medium). The cells are taken in
/// label order, each chance one uniform number from the model's generator: reproducible, and
/// resumed exactly from a checkpoint.
struct death_rule {
  std::vector<std::string> types;
  double volume_below = 0;  ///< 0: no volume condition
  double probability = 0;   ///< per cell per run of the rule; 0: none
  std::uint64_t every = 1;

  static constexpr std::array<parameter_info, 4> parameters{{
      {"types", parameter_kind::texts, 0, 0, "", "", "the types that die", "", ""},
      {"volume_below", parameter_kind::real, 0, 1e9, "0", "sites", "a cell dies once its volume is below this (0: never by volume)", "", ""},
      {"probability", parameter_kind::real, 0, 1, "0", "", "else the chance that a cell dies each time the rule runs", "", ""},
      {"every", parameter_kind::integer, 1, 1e12, "1", "MCS", "how often the rule runs", "Steppable@Frequency", ""},
  }};
};

/// Secretion into the field by every site of a type (CompuCell3D's Secretion Type=…), or only by
/// its sites with a face neighbour of type `on_contact_with` (SecretionOnContact).
struct field_secretion {
  std::string type;
  double rate = 0;  ///< amount per site per MCS
  std::string on_contact_with;  ///< empty: every site of the type
};
/// Uptake from the field by every site of a type, the medium included (CompuCell3D's
/// <Uptake Type MaxUptake RelativeUptakeRate>): min(max, relative · F) per site per MCS.
struct field_uptake {
  std::string type;
  double max = 0;       ///< amount per site per MCS
  double relative = 0;  ///< fraction of the site's value per MCS
};
/// Chemotaxis of a type on the field (CompuCell3D's ChemotaxisByType: Lambda, SaturationCoef,
/// SaturationLinearCoef, ChemotactTowards); λ > 0 attracts up the gradient (hamiltonian/chemotaxis.hpp).
struct field_chemotaxis {
  std::string type;
  double lambda = 0;
  chemotaxis_formula formula = chemotaxis_formula::simple;
  double saturation = 0;
  std::vector<std::string> towards;  ///< empty: every type
};
/// One diffusing field (CompuCell3D's DiffusionSolverFE: explicit Euler, its substeps and
/// stability bound, no-flux or periodic as the lattice), its sources and the chemotaxis on it.
struct field_spec {
  std::string name = "field";
  double diffusion = 0, decay = 0;
  std::vector<field_secretion> secretion;
  std::vector<field_uptake> uptake;
  std::vector<field_chemotaxis> chemotaxis;
  chemotaxis_algorithm algorithm = chemotaxis_algorithm::regular;  ///< CompuCell3D's default

  static constexpr std::array<parameter_info, 13> parameters{{
      {"name", parameter_kind::text, 0, 0, "field", "", "the field's name (outputs, VTI arrays)", "DiffusionField@Name", ""},
      {"diffusion", parameter_kind::real, 0, 1e6, "0", "sites^2/MCS", "diffusion constant D", "DiffusionData/DiffusionConstant", ""},
      {"decay", parameter_kind::real, 0, 1, "0", "1/MCS", "decay rate", "DiffusionData/DecayConstant", ""},
      {"secretion.type", parameter_kind::text, 0, 0, "", "", "the secreting type", "SecretionData/Secretion@Type", ""},
      {"secretion.rate", parameter_kind::real, -1e6, 1e6, "", "amount/site/MCS", "secretion rate (negative: a constant sink)", "SecretionData/Secretion", ""},
      {"secretion.on_contact_with", parameter_kind::text, 0, 0, "", "", "only sites touching this type", "SecretionOnContact@SecreteOnContactWith", ""},
      {"uptake.type", parameter_kind::text, 0, 0, "", "", "the uptaking type (Medium allowed)", "Uptake@Type", ""},
      {"uptake.max", parameter_kind::real, 0, 1e6, "0", "amount/site/MCS", "the most a site takes up per MCS", "Uptake@MaxUptake", ""},
      {"uptake.relative", parameter_kind::real, 0, 1, "0", "1/MCS", "the fraction of a site's value taken up per MCS (capped by max)", "Uptake@RelativeUptakeRate", ""},
      {"chemotaxis.type", parameter_kind::text, 0, 0, "", "", "the chemotaxing type", "ChemotaxisByType@Type", ""},
      {"chemotaxis.lambda", parameter_kind::real, -1e9, 1e9, "", "energy/amount", "lambda (> 0: attraction up the gradient)", "ChemotaxisByType@Lambda", ""},
      {"chemotaxis.saturation", parameter_kind::real, 0, 1e9, "0", "", "saturation coefficient (formula saturation or saturation_linear)", "ChemotaxisByType@SaturationCoef", ""},
      {"algorithm", parameter_kind::text, 0, 0, "regular", "", "whose parameters apply to a copy", "Chemotaxis/Algorithm", "", "regular|merks|reciprocated"},
  }};
};

/// What runs after the sweep of an MCS, in the file's order (CompuCell3D's steppables).
using rule_spec = std::variant<growth_rule, division_rule, death_rule>;

/// A whole tissue model: what a model file (or CompuCell3D's XML) describes.
struct tissue_spec {
  std::string name = "tissue";
  std::vector<int> extent;          ///< 2 or 3 axes
  std::vector<boundary> boundaries;  ///< one per axis
  double temperature = 10;
  int copy_order = 1, contact_order = 1, surface_order = 1;
  chosen_sampler::kind sampler = chosen_sampler::kind::automatic;
  /// How uniform attempts are drawn (the uniform sampler, auto's uniform phases, the parallel
  /// sweep's blocks): lanes by default; serial is the stream of every run before the key.
  uniform_draws draws = uniform_draws::lanes;
  activity_mean act_mean = activity_mean::geometric;  ///< Artistoo's ACT_MEAN
  std::uint64_t seed = 1;
  /// The parallel sweep (mc/parallel_sweep.hpp) when the subdomains (resolved_subdomains) are more
  /// than one: the lattice in `subdomains` pieces (0: up to four per thread) swept on `threads`
  /// threads. The output depends on the subdomains, never on the threads; 1 thread and no
  /// subdomains given (the default) is the serial sweep.
  int threads = 1;
  int subdomains = 0;
  /// The label width: 16 (up to 65 534 cells at once), 32, or 0 — automatic: 32 when the
  /// initialisers alone place more cells than 16 bits hold (label_bits_of). The output does not
  /// depend on it (the frames' label arrays are written at this width).
  int label_bits = 0;
  std::uint64_t steps = 1000;  ///< MCS at `temperature`
  std::uint64_t anneal = 0;    ///< then MCS at T = 0 (CompuCell3D's Anneal)
  std::vector<tissue_type> types;  ///< the medium is implicit (type 0)
  std::vector<type_pair_energy> contact;
  /// J between compartments of one cell (CompuCell3D's ContactInternal; 0 where not given, as
  /// without that plugin): a cell has several compartments when a PIF with clusters makes them.
  std::vector<type_pair_energy> contact_internal;
  std::vector<initializer_spec> initializers;
  std::vector<rule_spec> rules;
  std::vector<field_spec> fields;  ///< the diffusing fields, solved in this order after the sweep, before the rules

  static constexpr std::array<parameter_info, 17> parameters{{
      {"act_mean", parameter_kind::text, 0, 0, "geometric", "", "the Act model's mean over a site's Moore neighbours of its cell", "", "ACT_MEAN",
       "geometric|arithmetic"},
      {"steps", parameter_kind::integer, 0, 1e12, "1000", "MCS", "Monte Carlo steps at the temperature", "Potts/Steps", ""},
      {"anneal", parameter_kind::integer, 0, 1e12, "0", "MCS", "then steps at T = 0 (every uphill copy rejected)", "Potts/Anneal", ""},
      {"dimensions", parameter_kind::integers, 1, 65535, "", "sites", "lattice extent per axis: 2 or 3 axes", "Potts/Dimensions", ""},
      {"boundaries", parameter_kind::texts, 0, 0, "bounded on every axis", "", "per axis", "Potts/Boundary_x|y|z", "torus",
       "bounded|periodic"},
      {"temperature", parameter_kind::real, 1e-9, 1e9, "10", "energy", "the Metropolis temperature T (> 0)", "Potts/Temperature", "T"},
      {"copy_order", parameter_kind::integer, 1, 4, "from the conventions", "", "neighbour order of copy targets",
       "Potts/NeighborOrder", ""},
      {"contact_order", parameter_kind::integer, 1, 4, "from the conventions", "", "neighbour order of the contact energy",
       "Contact/NeighborOrder", ""},
      {"surface_order", parameter_kind::integer, 1, 3, "from the conventions", "", "neighbour order of surfaces (1, or 2 in 2D / 3 in 3D with contact order the same)",
       "", ""},
      {"conventions", parameter_kind::text, 0, 0, "compucell3d", "",
       "the peer whose neighbour-order defaults apply: compucell3d (1, 1, 1) or artistoo (Moore everywhere: 2 in 2D, 3 in 3D)", "",
       "", "compucell3d|artistoo"},
      {"sampler", parameter_kind::text, 0, 0, "auto", "", "copy-attempt sampler: auto, pairs, boundary, uniform (all N exact attempts per MCS) or artistoo (Artistoo's clock: attempts until the sum of 1/|border| reaches 1)", "", "CPM.timeStep", "auto|pairs|boundary|uniform|artistoo"},
      {"uniform_draws", parameter_kind::text, 0, 0, "lanes", "",
       "how uniform attempts are drawn (the same law): lanes (16 at a time from 8 generators, vectorised) or serial (one number per "
       "attempt: the random stream of runs before this key, and of run folders that lack it)", "", "", "lanes|serial"},
      {"seed", parameter_kind::integer, 0, 9.2e18, "1", "", "random seed (initialisers, then the sweeps)", "Potts/RandomSeed", "seed"},
      {"threads", parameter_kind::integer, 1, 1024, "1", "", "threads of the sweep and the fields' solver (more than 1: the parallel sweep; the output does not depend on them)", "", ""},
      {"subdomains", parameter_kind::integer, 0, 65535, "0: up to four per thread (halves >= 16 sites)", "",
       "pieces of the lattice for the parallel sweep: the output depends on them (1 with 1 thread: the serial sweep)", "", ""},
      {"label_bits", parameter_kind::integer, 0, 32, "0: automatic (16, or 32 when the initialisers place more than 65 534 cells)", "bits",
       "label width, 16 or 32 (0: automatic): 16 holds 65 534 cells at once, 32 more at 2 more bytes per site; the output does not depend on it", "", ""},
      {"J", parameter_kind::real, -1e9, 1e9, "0 for a pair not listed (CompuCell3D's)", "energy/bond",
       "contact energy of a type pair: [contact] energies = [[\"A\", \"B\", J], ...]", "Contact/Energy", "J"},
  }};
};

/// Checks everything a tissue_spec says that needs no lattice: extents, boundaries (a periodic
/// axis at least 5 sites), T, orders and their combination, every type name known and unique,
/// every number finite and in range, initialisers' sizes. std::invalid_argument names the key.
void check(const tissue_spec& spec);

/// The subdomains the parallel sweep of `spec` uses: spec.subdomains, or for 0 the default for
/// its threads (decomposition::default_count: up to four per thread, halves ≥ 16 sites); 1 is the
/// serial sweep. Checks the spec first (std::invalid_argument).
[[nodiscard]] int resolved_subdomains(const tissue_spec& spec);

/// The label width in bits (16 or 32) of the lattice of `spec`: spec.label_bits, or for 0 32 when
/// the initialisers place more cells than 16-bit labels hold (uniform and blob layouts counted,
/// a PIF file's lines taken as an upper bound), 16 otherwise. Checks the spec first
/// (std::invalid_argument).
[[nodiscard]] int label_bits_of(const tissue_spec& spec);

/// Why the parallel sweep of `spec` cannot be spread over processes distributed (sharing::
/// distributed: each keeping only the planes it sweeps), or "" when it can: it needs more than one
/// subdomain, no member lists (fields, divisions and deaths read them) and no term with state of
/// its own at every copy (the surface constraint, the Act model).
[[nodiscard]] std::string distributed_refusal(const tissue_spec& spec);

/// The runtime Hamiltonian and sweep of a tissue (contact, volume, surface, connectivity with the
/// chosen orders); one per model (lib/model/tissue_impl.hpp).
template <std::size_t Dim, class Label = std::uint16_t>
class tissue_engine;

/// A tissue model. Label is its lattice's label type: std::uint16_t (up to 65 534 cells at
/// once) or std::uint32_t; the spec's label_bits, when not 0, must be its width, and with 0
/// the labels must hold the initialisers' cells (std::invalid_argument naming potts.label_bits).
/// with_tissue_type() picks the type a spec needs.
template <std::size_t Dim, class Label = std::uint16_t>
class tissue {
 public:
  using lattice_type = cellpotts::lattice<Dim, Label>;
  using label_type = typename lattice_type::label_type;
  static constexpr std::size_t dimension = Dim;
  /// The model name checkpoints carry ("tissue-2d-v2", "tissue-3d-v2"; v2: the optional terms in
  /// one section, term.2 — a v1 checkpoint is refused by its name rather than misread).
  static std::string checkpoint_model() { return "tissue-" + std::to_string(Dim) + "d-v2"; }

  /// Builds the lattice, the types, the terms and the sweep, then runs the initialisers (with
  /// the generator seeded from spec.seed, which the sweeps then continue).
  explicit tissue(tissue_spec spec);
  /// One process's share of a distributed run (sharing::distributed): its lattice keeps only
  /// `window`'s planes (window_of) and no initialiser runs — load() then gives it the run's state.
  tissue(tissue_spec spec, plane_window window);
  /// How a process of a distributed run starts: from a share of a whole tissue's state (load()),
  /// or by running the initialisers itself on its window (windows_set_up(spec)), every process
  /// painting every site in the same order — its planes' sites kept, every label's totals
  /// followed — so that no process builds the whole lattice.
  enum class window_start { from_share, by_initialisers };
  tissue(tissue_spec spec, plane_window window, window_start start);
  /// Whether each process of a distributed run of `spec` can run the initialisers on its own
  /// window (window_start::by_initialisers): at most one initialiser, a blob or a uniform box —
  /// cubes that paint each site at most once, over medium (lattice::set_label). A PIF file, or
  /// several initialisers that may paint a site twice, start from a whole tissue's share.
  [[nodiscard]] static bool windows_set_up(const tissue_spec& spec);
  /// The planes process `rank` of `ranks` keeps in a distributed run of `spec`
  /// (decomposition::window_of with the sweep's ghost planes).
  [[nodiscard]] static plane_window window_of(const tissue_spec& spec, int rank, int ranks);
  ~tissue();
  tissue(const tissue&) = delete;
  tissue& operator=(const tissue&) = delete;

  /// One MCS: the sweep (at T = 0 once spec().steps have run: the anneal), then the rules due.
  void step();
  [[nodiscard]] std::uint64_t mcs() const noexcept { return mcs_; }
  [[nodiscard]] const sweep_counts& counts() const noexcept { return counts_; }
  /// The parallel sweep's layout ("2 x 1 x 1 subdomains, 2 colours"), empty for the serial
  /// sweep; and the attempts it held back (a cell in two blocks' zones) so far in this process.
  [[nodiscard]] std::string sweep_layout() const;
  [[nodiscard]] std::uint64_t held_back() const;
  /// Distributed: brings a process that keeps every plane (built whole) up to date beyond its
  /// own window (parallel_sweep::gather_whole; collective, every process in step). Between two
  /// calls such a lattice is current only in its window. No-op otherwise. (The command line's
  /// rank 0 keeps a window and writes from planes: for_each_plane_at_writer.)
  void gather_whole();
  /// Distributed: brings process 0 (the writer, windowed or not) every cell's totals (volumes,
  /// centres) without the sites (parallel_sweep::gather_totals; collective, as gather_whole):
  /// what rows of volumes and centres, and summed_total_energy, need. No-op otherwise.
  void gather_totals();
  /// What output rows read from the sites, over the whole lattice: contact_bonds_by_type,
  /// neighbour_table (lattice/contacts.hpp) and surfaces() of lattice(). Distributed, every process
  /// counts its own planes and process 0 gets the sum, the others their share (collective:
  /// every process calls them in step); otherwise the plain counts.
  [[nodiscard]] std::vector<std::int64_t> summed_contact_bonds_by_type();
  [[nodiscard]] std::vector<std::vector<neighbour_contact>> summed_neighbour_table();
  [[nodiscard]] std::vector<std::int64_t> summed_surfaces();
  /// Distributed, at process 0 (the writer): visits the sites of the planes of `w` (empty: all)
  /// in order, its own from its lattice and the others' sent by their processes, which call
  /// serve_writer() at the same point of the run until this one calls writer_done()
  /// (parallel_sweep::planes_at_writer). Otherwise the lattice's own planes.
  void for_each_plane_at_writer(const plane_window& w, const plane_visitor<label_type, typename lattice_type::image_type>& visit);
  void serve_writer();
  void writer_done();
  /// The sites for a writer as a plane_source (for_each_plane_at_writer), valid while this is.
  [[nodiscard]] typename lattice_type::planes_type planes_at_writer();
  /// total_energy() of a distributed run at process 0, each process's planes' share of the
  /// interface term summed there (collective; its totals gathered first: gather_totals) — the
  /// same energy, rounded in another order; total_energy() otherwise.
  [[nodiscard]] double summed_total_energy();
  /// A distributed sweep's traffic from this process (parallel_sweep::halo); zeros otherwise.
  [[nodiscard]] halo_traffic halo() const;
  /// Sweeps on `threads` threads from now on (the parallel sweep's; the output is unchanged).
  void set_threads(int threads);
  /// Shares the parallel sweep's subdomains with other processes (MPI ranks) from now on: each
  /// process holds the whole model and steps it in step with the others, sweeping its share and
  /// replaying theirs (mc/parallel_sweep.hpp); the output is unchanged. `peers` must outlive the
  /// model or be replaced (nullptr: this process alone). std::invalid_argument for a model of
  /// one subdomain or more processes than subdomains.
  /// The parallel sweep spread over `peers` (parallel_sweep::spread_over); distributed only when
  /// distributed_refusal(spec()) is empty.
  void spread_over(sweep_peers* peers, sharing how = sharing::replicated);

  [[nodiscard]] const tissue_spec& spec() const noexcept { return spec_; }
  [[nodiscard]] const lattice_type& lattice() const noexcept { return lat_; }
  /// The lattice to change between steps (set_label, divide, remove): terms follow every change
  /// through its change listener.
  [[nodiscard]] lattice_type& lattice() noexcept { return lat_; }
  [[nodiscard]] rng& generator() noexcept { return g_; }
  /// The type called `name` (Medium/medium: type 0); std::invalid_argument when there is none.
  [[nodiscard]] type_id type(std::string_view name) const;
  /// The cells (one label each) made so far and alive (volume > 0).
  [[nodiscard]] std::size_t cell_count() const;

  /// Gives label `l` its type's defaults (volume, surface, connectivity). With a surface
  /// constraint the surfaces are recounted: O(sites).
  void adopt(label_type l);
  /// A cell's own volume target and λ, surface target and λ (overriding its type's).
  void set_cell_volume(label_type l, double lambda, double target);
  void set_cell_surface(label_type l, double lambda, double target);
  /// A cell's own chemotaxis λ on the field (CompuCell3D: its ChemotaxisData, cd.setLambda);
  /// formula, saturation and ChemotactTowards stay its type's. NaN: back to its type's. A
  /// daughter inherits it; set_type and remove clear it. In the checkpoint.
  void set_cell_chemotaxis(label_type l, double lambda, std::size_t field = 0);
  /// The cell's own λ, NaN when it chemotaxes as its type.
  [[nodiscard]] double cell_chemotaxis(label_type l, std::size_t field = 0) const;
  /// A cell's current (λ, target) of the volume and of the surface constraint.
  [[nodiscard]] std::pair<double, double> cell_volume(label_type l) const;
  [[nodiscard]] std::pair<double, double> cell_surface(label_type l) const;
  /// Every label's surface now (index = label): the neighbour pairs of the surface order with
  /// another label, as CompuCell3D's SurfaceTracker counts them — the surface term's kept count
  /// for the cells it constrains, a scan of the lattice for the others (O(sites)).
  [[nodiscard]] std::vector<std::int64_t> surfaces() const;
  /// Divides the cell of label `l` by a plane through its centre of mass (life_cycle.hpp:
  /// CompuCell3D's random / major / minor axis orientation) and, as CompuCell3D's
  /// MitosisSteppable does by default, halves the mother's target volume and gives the
  /// daughter the mother's parameters (volume, surface, connectivity). The daughter's label,
  /// or none when one side of the plane would be empty.
  std::optional<label_type> divide(label_type l, division_axis axis);
  /// Removes the cell of label `l` (its sites become medium; the label is reused later).
  void remove(label_type l);
  /// Changes the type of the cell of label `l` (CompuCell3D's cell.type = …) and gives it the
  /// new type's defaults, as CompuCell3D's by-type plugins read the new type's values.
  void set_type(label_type l, std::string_view type_name);
  /// Field `field`'s padded storage (index it with lattice().index()); empty if there is no
  /// such field (fields are numbered in the spec's order; field_index finds one by name).
  [[nodiscard]] std::span<const double> field_storage(std::size_t field = 0) const noexcept;
  [[nodiscard]] std::size_t field_count() const noexcept { return spec_.fields.size(); }
  /// The number of the field called `name`; std::invalid_argument naming the fields otherwise.
  [[nodiscard]] std::size_t field_index(std::string_view name) const;
  /// Replaces field `field` at every site (values in site order, x fastest: a C-order (z, y, x)
  /// array), each a concentration (finite, >= 0) — checked whole before anything is written.
  /// The terms read the field where they need it, so nothing else is to update.
  void set_field(std::span<const double> values, std::size_t field = 0);
  /// A new cell of type `type` (no sites yet) with its type's defaults, as CompuCell3D's
  /// self.new_cell(type): paint its sites with set_labels. std::invalid_argument for Medium or
  /// an unknown type.
  label_type new_cell(std::string_view type);
  /// Replaces the labels (one per site, x fastest, as lattice().geo().real_site(k)): every value
  /// checked (a label of the lattice — medium, a cell's, a frozen environment's — never the
  /// outside) before any site changes; then each changed site is set, the terms following every
  /// change (CompuCell3D's cell_field[x, y, z] = cell). std::invalid_argument otherwise, the
  /// lattice unchanged.
  void set_labels(std::span<const std::int64_t> labels);
  /// Σ of the conservative terms' totals, counted from the lattice.
  [[nodiscard]] double total_energy() const;

  /// The whole state in one call: sweep, lattice, terms (connectivity included), generator,
  /// counters; load() after building the model afresh from the same spec.
  void save(io::checkpoint_archive& a) const;
  /// save() with the sites `from` gives (a distributed run's writer: planes_at_writer()).
  void save(io::checkpoint_archive& a, const typename lattice_type::planes_type& from) const;
  void load(const io::checkpoint_archive& a);
  /// What process `rank` of a distributed run needs of this (whole) tissue's state but for its
  /// planes' sites: save()'s sections with the lattice's as io::save_lattice_share writes it for
  /// `window` (window_of(spec(), rank, ranks)). The share's tissue, built with that window,
  /// load()s it; the sites follow in pieces (io::emit_share_sites, io::take_share_sites).
  void save_share(io::checkpoint_archive& a, const plane_window& window) const;

 private:
  tissue(tissue_spec spec, plane_window window, bool initialise, bool windowed_start);
  void require_distributable() const;
  /// save() and save_share(): the window's share, or with the sites `from` gives.
  void save_with(io::checkpoint_archive& a, const plane_window& window, const typename lattice_type::planes_type* from) const;
  void adopt(label_type l, bool recount);
  void apply(const rule_spec& r);
  /// The labels new cells take must be free: std::length_error naming potts.label_bits otherwise.
  void require_labels(std::size_t n, const char* what) const;
  /// Member lists from now on (divisions and removals read a cell's sites from them).
  void keep_members();
  /// surfaces() counted over the sites of `planes` only (whole: every site, and the kept counts).
  [[nodiscard]] std::vector<std::int64_t> surfaces_of(const plane_window& planes) const;
  tissue_spec spec_;
  lattice_type lat_;
  rng g_;
  std::unique_ptr<tissue_engine<Dim, Label>> engine_;
  std::uint64_t mcs_ = 0;
  sweep_counts counts_{};
};

extern template class tissue<2, std::uint16_t>;
extern template class tissue<3, std::uint16_t>;
extern template class tissue<2, std::uint32_t>;
extern template class tissue<3, std::uint32_t>;

/// Calls f(std::type_identity<T>{}) with T the tissue type `spec` needs — its dimension and its
/// label width (label_bits_of) — and returns what f returns (every call must return one type).
template <class F>
decltype(auto) with_tissue_type(const tissue_spec& spec, F&& f) {
  const bool wide = label_bits_of(spec) == 32;
  if (spec.extent.size() == 2)
    return wide ? f(std::type_identity<tissue<2, std::uint32_t>>{}) : f(std::type_identity<tissue<2, std::uint16_t>>{});
  return wide ? f(std::type_identity<tissue<3, std::uint32_t>>{}) : f(std::type_identity<tissue<3, std::uint16_t>>{});
}

}  // namespace cellpotts::model
