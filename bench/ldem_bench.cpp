// SPDX-License-Identifier: Apache-2.0
// Sample runs:
//   build/release/bench/ldem_bench             # table of every figure
//   build/release/bench/ldem_bench --json      # one JSON array of records
//   build/release/bench/ldem_bench --quick     # tiny lattices (the CI smoke run)
//
// Description: the speed of the LDEM time loop in bar updates per second
// (bars x steps / wall seconds) and the memory in bytes per node (peak
// resident set / nodes), for the Simulation 1 lattice, a lattice 10x larger,
// and four sizes from 1e4 to 1e7 nodes; and Simulation 1 end to end through
// the run interface. Each measurement runs in its own child process, so that
// its peak resident set is its own: warm-up steps, then repetitions, median.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "io/scenario_file.hpp"
#include "lattice/absorbing_layer.hpp"
#include "lattice/bar_strength.hpp"
#include "model/validate.hpp"
#include "reference_kernel.hpp"
#include "run/run.hpp"
#include "solver/simulation.hpp"
#include "solver/stable_step.hpp"

namespace {

constexpr const char* kUsage =
    "usage: ldem_bench [--quick] [--json] [--filter TEXT] [--anchor PATH] [--repeats N]\n"
    "  Prints the LDEM time loop's speed (bar updates per second) and memory (bytes per\n"
    "  node) for Simulation 1's lattice, one 10x larger, four sizes, and Simulation 1 end\n"
    "  to end; each case in its own child process. Speeds are figures, never pass/fail.\n"
    "  --quick        tiny lattices only (the CI smoke run)\n"
    "  --json         one JSON array of records instead of one record per line\n"
    "  --filter TEXT  only the cases whose \"lattice/variant\" contains TEXT\n"
    "  --anchor PATH  run this anchor kernel (../shared/bench/anchor_kernel.cpp, built as\n"
    "                 build/release/bench/anchor_kernel) just before every kernel case, on\n"
    "                 the same cells and threads, and print ratio_to_anchor records\n"
    "  --repeats N    run the whole list N times, interleaved (round 0, 1, ...)\n"
    "  --help, -h     this text\n";

using Clock = std::chrono::steady_clock;
using ldem::Model;

struct Case {
  std::string lattice;  // sim1, sim1x10, size-N
  std::uint32_t nx, ny, nz;
  // elastic-nonlinear, elastic-linear, damage, e2e-stable-dt, e2e-paper-dt; a kernel
  // variant ending in -nu035 has nu = 0.35, so the dilatation term (docs/poisson.md),
  // in -nu035-bars the bars-only lattice at that nu (the paper's, same work per step).
  std::string variant;
  int threads;
  int steps;
};

double peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return double(u.ru_maxrss) * 1024.0;
}

// Simulation 1's faces on a box of the given cells (L = 0.5 m, dense sand).
// With `damage`, the ground has Section 4's damage law and G_f field (SPEC 3).
Model sim1_like(std::uint32_t nx, std::uint32_t ny, std::uint32_t nz, bool linear, bool damage,
                double poisson_ratio = 0.25) {
  Model m;
  m.name = "bench";
  m.domain = {{0, 0, 0}, nx, ny, nz, 0.5};
  m.materials.push_back({"ground", 0.33e9, poisson_ratio, 1750, 0.0});
  if (damage) m.materials[0].damage = ldem::DamageModel{50, 0.8, 6.73, {0.5, 0.5, 0.5}, 1};
  m.cell_material.assign(std::size_t(nx) * ny * nz, 0);
  using ldem::BoundaryKind;
  m.faces = {BoundaryKind::Symmetry, BoundaryKind::Absorbing, BoundaryKind::Symmetry,
             BoundaryKind::Symmetry, BoundaryKind::Absorbing, BoundaryKind::Free};
  m.geometry = linear ? ldem::Geometry::Linearised : ldem::Geometry::Nonlinear;
  // Simulation 1's default absorbing layer in front of the absorbing faces,
  // as a validated Simulation 1 has.
  m.absorbing_layer = ldem::default_absorbing_layer(m.materials[0], 50);
  m.excitations.push_back(
      {"source", 0.002, ldem::TimeFunction(ldem::SineBurst{50, 0.02, 0.12}),
       ldem::PrescribedDisplacementTarget{{0.25, 0.25, nz * 0.5 - 0.25}, ldem::Axis::Z, 0.12}});
  const ldem::LatticeGrid g(nx, ny, nz);
  m.report.nodes = g.node_count();
  m.report.bars = g.bar_count();
  return m;
}

// The lattice and a step below the stability limit (the speed does not
// depend on it), without prepare()'s checks and stability estimate: the
// kernel cases time the steps only.
ldem::Prepared sim1_like_prepared(const Model& m) {
  ldem::Prepared p;
  p.lattice = ldem::assemble(m);
  ldem::assign_bar_strengths(m, p.lattice);
  p.time_step.dt = 0.9 * 0.6 * 0.5 / std::sqrt(0.33e9 / 1750);
  return p;
}

// With `dt_limit` (s, the lattice's stable step), also the simulated time per
// second at that step: the dilatation term enlarges the step.
void print_kernel_record(const Case& c, std::uint64_t nodes, std::uint64_t bars,
                         double seconds_per_step, double resident_bytes, double dt_limit = 0) {
  char extra[96] = "";
  if (dt_limit > 0) {
    std::snprintf(extra, sizeof extra,
                  ", \"dt_limit\": %.6g, \"simulated_seconds_per_second\": %.6g", dt_limit,
                  dt_limit / seconds_per_step);
  }
  std::printf(
      "{\"lattice\": \"%s\", \"variant\": \"%s\", \"threads\": %d, \"nodes\": %llu, \"bars\": "
      "%llu, \"steps\": %d, \"seconds_per_step\": %.6g, \"bar_updates_per_second\": %.6g, "
      "\"bytes_per_node\": %.1f%s}\n",
      c.lattice.c_str(), c.variant.c_str(), c.threads, static_cast<unsigned long long>(nodes),
      static_cast<unsigned long long>(bars), c.steps * 5, seconds_per_step,
      double(bars) / seconds_per_step, resident_bytes / double(nodes), extra);
}

// The project's hand-tuned reference kernel on the same cells (reference_kernel.hpp).
void run_reference_case(const Case& c) {
  const ldem::bench::ReferenceTiming t =
      ldem::bench::time_reference_kernel(c.nx, c.ny, c.nz, c.threads, c.steps);
  print_kernel_record(c, t.nodes, t.bars, t.seconds_per_step, t.resident_bytes);
}

// Times the step loop: median seconds per step over repetitions.
void run_kernel_case(const Case& c) {
  const std::size_t suffix = c.variant.find("-nu035");
  const bool nu035 = suffix != std::string::npos;
  const std::string base = nu035 ? c.variant.substr(0, suffix) : c.variant;
  Model m =
      sim1_like(c.nx, c.ny, c.nz, base == "elastic-linear", base == "damage", nu035 ? 0.35 : 0.25);
  m.materials[0].dilatation_lattice = !c.variant.ends_with("-bars");
  ldem::Prepared prepared = sim1_like_prepared(m);
  // The real limit only for the elastic pairs compared per simulated second.
  const double dt_limit = base == "elastic-nonlinear" && c.lattice == "sim1"
                              ? ldem::estimate_stability(prepared.lattice).dt_limit
                              : 0.0;
  auto sim = ldem::Simulation::create(m, std::move(prepared), {c.threads});
  if (!sim.ok()) {
    std::fprintf(stderr, "%s\n", sim.status().to_string().c_str());
    std::exit(1);
  }
  auto& s = *sim.value();
  for (int i = 0; i < 3; ++i) {  // warm-up
    s.compute_step();
    s.commit_step();
  }
  std::vector<double> per_step;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = Clock::now();
    for (int i = 0; i < c.steps; ++i) {
      s.compute_step();
      s.commit_step();
    }
    per_step.push_back(std::chrono::duration<double>(Clock::now() - t0).count() / c.steps);
  }
  std::sort(per_step.begin(), per_step.end());
  print_kernel_record(c, m.report.nodes, m.report.bars, per_step[per_step.size() / 2],
                      peak_rss_bytes(), dt_limit);
}

// Simulation 1 end to end: load, validate, run, write the result file.
void run_e2e_case(const Case& c) {
  spdlog::set_level(spdlog::level::warn);  // stdout carries only the record
  const auto t0 = Clock::now();
  auto scenario = ldem::load_scenario(std::string(LDEM_SOURCE_DIR) + "/examples/sim1.textproto");
  if (!scenario.ok()) std::exit(1);
  if (c.variant == "e2e-paper-dt") scenario.value().mutable_time()->set_fixed_dt(7e-5);
  auto model = ldem::validate(scenario.value());
  if (!model.ok()) {
    std::fprintf(stderr, "%s\n", model.status().to_string().c_str());
    std::exit(1);
  }
  auto prepared = ldem::prepare(model.value());
  if (!prepared.ok()) {
    std::fprintf(stderr, "%s\n", prepared.status().to_string().c_str());
    std::exit(1);
  }
  const auto t_validated = Clock::now();
  const auto path =
      std::filesystem::temp_directory_path() / ("ldem_bench_" + std::to_string(getpid()) + ".h5");
  ldem::RunObserver quiet;
  ldem::RunRequest request;
  request.model = &model.value();
  request.output = path;
  request.threads = c.threads;
  auto out = ldem::run(request, std::move(prepared).value(), quiet);
  const double total = std::chrono::duration<double>(Clock::now() - t0).count();
  std::filesystem::remove(path);
  if (!out.ok()) std::exit(1);
  const double validate_s = std::chrono::duration<double>(t_validated - t0).count();
  std::printf(
      "{\"lattice\": \"sim1\", \"variant\": \"%s\", \"threads\": %d, \"nodes\": %llu, \"bars\": "
      "%llu, \"steps\": %llu, \"wall_seconds\": %.4g, \"validate_seconds\": %.4g, "
      "\"kernel_seconds\": %.4g, \"bar_updates_per_second\": %.6g, \"bytes_per_node\": %.1f}\n",
      c.variant.c_str(), c.threads, static_cast<unsigned long long>(model->report.nodes),
      static_cast<unsigned long long>(model->report.bars),
      static_cast<unsigned long long>(out->info.steps), total, validate_s, out->info.kernel_seconds,
      double(out->info.steps) * double(model->report.bars) / total,
      peak_rss_bytes() / double(model->report.nodes));
}

// The value of `key` in one of our own flat JSON records ("" / NaN if absent).
std::string text_field(const std::string& record, const std::string& key) {
  const std::string tag = "\"" + key + "\": \"";
  const std::size_t at = record.find(tag);
  if (at == std::string::npos) return {};
  const std::size_t begin = at + tag.size();
  return record.substr(begin, record.find('"', begin) - begin);
}
double number_field(const std::string& record, const std::string& key) {
  const std::string tag = "\"" + key + "\": ";
  const std::size_t at = record.find(tag);
  return at == std::string::npos ? std::nan("")
                                 : std::strtod(record.c_str() + at + tag.size(), nullptr);
}

// Figures that relate measurements of one run: each kernel's speed as a ratio
// to the reference kernel on the same lattice and thread count, a damage
// kernel's to the elastic one it adds to, and the share of an end-to-end
// run's wall time spent outside its own time steps (the run's kernel_seconds:
// in the same process, so never negative).
std::vector<std::string> derived_records(const std::vector<std::string>& records) {
  auto find = [&](const std::string& lattice, const std::string& variant, double threads) {
    for (const std::string& r : records) {
      if (text_field(r, "lattice") == lattice && text_field(r, "variant") == variant &&
          number_field(r, "threads") == threads)
        return &r;
    }
    return static_cast<const std::string*>(nullptr);
  };
  std::vector<std::string> out;
  char line[512];
  auto ratio = [&](const std::string& r, const std::string* to, const char* name) {
    if (!to) return;
    std::snprintf(
        line, sizeof line,
        "{\"lattice\": \"%s\", \"variant\": \"%s\", \"threads\": %g, \"%s\": %.3f}",
        text_field(r, "lattice").c_str(), text_field(r, "variant").c_str(),
        number_field(r, "threads"), name,
        number_field(r, "bar_updates_per_second") / number_field(*to, "bar_updates_per_second"));
    out.emplace_back(line);
  };
  for (const std::string& r : records) {
    const std::string lattice = text_field(r, "lattice"), variant = text_field(r, "variant");
    const double threads = number_field(r, "threads");
    if (variant == "reference-nonlinear") continue;
    if (variant.rfind("e2e", 0) == 0) {
      std::snprintf(line, sizeof line,
                    "{\"lattice\": \"%s\", \"variant\": \"%s\", \"threads\": %g, "
                    "\"share_outside_kernel\": %.3f}",
                    lattice.c_str(), variant.c_str(), threads,
                    1.0 - number_field(r, "kernel_seconds") / number_field(r, "wall_seconds"));
      out.emplace_back(line);
      continue;
    }
    ratio(r, find(lattice, "reference-nonlinear", threads), "ratio_to_reference");
    if (variant.rfind("damage", 0) == 0) {
      ratio(r, find(lattice, "elastic-nonlinear" + variant.substr(6), threads), "ratio_to_elastic");
    }
  }
  return out;
}

// Runs argv with OMP_NUM_THREADS = threads (if > 0) and returns its
// standard output, trailing newlines removed ("" if it did not run).
std::string capture_output(const std::vector<std::string>& argv, int threads) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    if (threads > 0) setenv("OMP_NUM_THREADS", std::to_string(threads).c_str(), 1);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  close(fds[1]);
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) out.append(buf, std::size_t(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return {};
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

std::string run_child(const char* self, const Case& c) {
  const std::string dims =
      std::to_string(c.nx) + "," + std::to_string(c.ny) + "," + std::to_string(c.nz);
  return capture_output({self, "--case", c.lattice, dims, c.variant, std::to_string(c.threads),
                         std::to_string(c.steps)},
                        0);
}

bool is_kernel_case(const Case& c) {
  return c.variant.rfind("e2e", 0) != 0 && c.variant != "reference-nonlinear";
}

// The number after `key` on the first line of `output` that starts with
// `line_start`; NaN if there is none.
double anchor_figure(const std::string& output, const std::string& line_start,
                     const std::string& key) {
  std::size_t begin = 0;
  while (begin < output.size()) {
    const std::size_t end = std::min(output.find('\n', begin), output.size());
    const std::string line = output.substr(begin, end - begin);
    const std::size_t at = line.find(key);
    if (line.rfind(line_start, 0) == 0 && at != std::string::npos) {
      return std::strtod(line.c_str() + at + key.size(), nullptr);
    }
    begin = end + 1;
  }
  return std::nan("");
}

// The anchor kernel (../shared/bench/anchor_kernel.cpp) on the cells of case
// c, nonlinear, with c's threads: its record, or "" if it failed. Its --ny is
// our z and its --nz our y. About 2.5e8 bar updates a repetition, median of 3.
std::string run_anchor(const std::string& anchor, const Case& c) {
  const double bars = double(ldem::LatticeGrid(c.nx, c.ny, c.nz).bar_count());
  const int steps = int(std::clamp(2.5e8 / bars, 5.0, 400.0));
  const std::string out = capture_output(
      {anchor, "--nl", "--nx", std::to_string(c.nx), "--ny", std::to_string(c.nz), "--nz",
       std::to_string(c.ny), "--steps", std::to_string(steps), "--reps", "3"},
      c.threads);
  const double rate = anchor_figure(out, "RESULT", "bar_updates_per_s=");
  const double bytes = anchor_figure(out, "allocated", "MB = ");
  if (!std::isfinite(rate)) return {};
  char line[512];
  std::snprintf(line, sizeof line,
                "{\"lattice\": \"%s\", \"variant\": \"anchor-nonlinear\", \"threads\": %d, "
                "\"beside\": \"%s\", \"steps\": %d, \"bar_updates_per_second\": %.6g, "
                "\"allocated_bytes_per_node\": %.1f}",
                c.lattice.c_str(), c.threads, c.variant.c_str(), steps, rate, bytes);
  return line;
}

// A kernel case's speed over the anchor's measured just before it.
std::string anchor_ratio(const std::string& record, const std::string& anchor_record) {
  char line[512];
  std::snprintf(line, sizeof line,
                "{\"lattice\": \"%s\", \"variant\": \"%s\", \"threads\": %g, "
                "\"ratio_to_anchor\": %.3f}",
                text_field(record, "lattice").c_str(), text_field(record, "variant").c_str(),
                number_field(record, "threads"),
                number_field(record, "bar_updates_per_second") /
                    number_field(anchor_record, "bar_updates_per_second"));
  return line;
}

// `record` with "round": r first (when the list runs more than once).
std::string in_round(const std::string& record, int round, int repeats) {
  if (repeats == 1 || record.empty()) return record;
  return "{\"round\": " + std::to_string(round) + ", " + record.substr(1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 7 && std::strcmp(argv[1], "--case") == 0) {
    Case c;
    c.lattice = argv[2];
    std::sscanf(argv[3], "%u,%u,%u", &c.nx, &c.ny, &c.nz);
    c.variant = argv[4];
    c.threads = std::atoi(argv[5]);
    c.steps = std::atoi(argv[6]);
    if (c.variant.rfind("e2e", 0) == 0) {
      run_e2e_case(c);
    } else if (c.variant == "reference-nonlinear") {
      run_reference_case(c);
    } else {
      run_kernel_case(c);
    }
    return 0;
  }
  bool json = false, quick = false;
  std::string filter, anchor;
  int repeats = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--json") {
      json = true;
    } else if (arg == "--quick") {
      quick = true;
    } else if (arg == "--filter" && i + 1 < argc) {
      filter = argv[++i];
    } else if (arg == "--anchor" && i + 1 < argc) {
      anchor = argv[++i];
    } else if (arg == "--repeats" && i + 1 < argc && std::atoi(argv[i + 1]) > 0) {
      repeats = std::atoi(argv[++i]);
    } else if (arg == "--help" || arg == "-h") {
      std::printf("%s", kUsage);
      return 0;
    } else {
      std::fprintf(stderr, "error: %s: unknown option or missing value\n%s", arg.c_str(), kUsage);
      return 2;
    }
  }
  std::vector<Case> cases;
  const int procs = int(sysconf(_SC_NPROCESSORS_ONLN));
  std::vector<int> thread_counts{1};
  if (procs > 1) thread_counts.push_back(2);
  if (quick) {
    for (int t : thread_counts) {
      for (const char* v : {"reference-nonlinear", "elastic-nonlinear", "damage"})
        cases.push_back({"tiny", 20, 4, 10, v, t, 5});
    }
  } else {
    for (const char* v :
         {"reference-nonlinear", "elastic-nonlinear", "elastic-nonlinear-nu035",
          "elastic-nonlinear-nu035-bars", "elastic-linear", "damage", "damage-nu035"}) {
      for (int t : thread_counts) {
        cases.push_back({"sim1", 240, 5, 48, v, t, 20});
        cases.push_back({"sim1x10", 240, 50, 48, v, t, 3});
      }
    }
    // Four sizes from ~1e4 to ~1e7 nodes, nodes ~ 2 n^3 for n^3 cells (ny = n/2).
    for (std::uint32_t n : {20u, 46u, 100u, 216u}) {
      cases.push_back({"size-" + std::to_string(n), n, n / 2, n, "elastic-nonlinear",
                       thread_counts.back(), n > 150 ? 2 : 10});
    }
    for (const char* v : {"e2e-stable-dt", "e2e-paper-dt"}) {
      cases.push_back({"sim1", 240, 5, 48, v, thread_counts.back(), 0});
    }
  }
  std::vector<std::string> records;
  auto emit = [&](const std::string& record) {
    records.push_back(record);
    if (!json) std::printf("%s\n", record.c_str());
    std::fflush(stdout);
  };
  for (int round = 0; round < repeats; ++round) {
    std::vector<std::string> measured;  // this round's, for the derived records
    for (const Case& c : cases) {
      if (!filter.empty() && (c.lattice + "/" + c.variant).find(filter) == std::string::npos)
        continue;
      std::string anchor_record;
      if (!anchor.empty() && is_kernel_case(c)) {
        anchor_record = run_anchor(anchor, c);
        if (anchor_record.empty()) {
          std::fprintf(stderr, "error: --anchor %s: no RESULT line with bar_updates_per_s\n",
                       anchor.c_str());
          return 1;
        }
        emit(in_round(anchor_record, round, repeats));
      }
      const std::string r = run_child(argv[0], c);
      if (r.empty()) {
        std::fprintf(stderr, "case %s %s failed\n", c.lattice.c_str(), c.variant.c_str());
        return 1;
      }
      measured.push_back(r);
      emit(in_round(r, round, repeats));
      if (!anchor_record.empty()) emit(in_round(anchor_ratio(r, anchor_record), round, repeats));
    }
    for (const std::string& r : derived_records(measured)) emit(in_round(r, round, repeats));
  }
  if (json) {
    std::printf("[\n");
    for (std::size_t i = 0; i < records.size(); ++i) {
      std::printf("  %s%s\n", records[i].c_str(), i + 1 < records.size() ? "," : "");
    }
    std::printf("]\n");
  }
  return 0;
}
