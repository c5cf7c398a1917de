/// fedem-reference: export a reference curve (CSV of two recorded series) from a fedem-run
/// output file, with a header saying where the points come from: fedem's own run, its case,
/// resolution, command, commit and run time. The case loader reads such a file as a reference
/// curve ('#' lines are comments, one line of names may precede the points).
///
///   fedem-reference OUT.h5 --x clamp_strain --y clamp_force_per_width -o REF.csv
///       [--points stage-ends|all] [--rerun "CASE.yaml --set k=v ..."] [--commit HASH]
///       [--resolution TEXT] [--note TEXT]... [--overwrite]
///
/// `--rerun` is the fedem-run command line (without the program name and without -o, --summary)
/// that made OUT.h5; scripts/regenerate_reference.sh reads it back to remake the file.
#include <boost/program_options.hpp>
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "fedem/core/error.hpp"
#include "fedem/io/output_reader.hpp"

namespace po = boost::program_options;

namespace {

/// Shortest text that reads back as the same double.
std::string number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// Four significant digits (run times).
std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string with_units(const fedem::io::OutputSeries& s) {
  return s.name + (s.units.empty() ? "" : " [" + s.units + "]") + (s.meaning.empty() ? "" : " (" + s.meaning + ")");
}

/// One line per run fact, from the output file's attributes and summary.
void write_header(std::ostream& o, const fedem::io::OutputFile& f, const fedem::io::OutputSeries& x,
                  const fedem::io::OutputSeries& y, const po::variables_map& vm, std::size_t points, std::size_t records,
                  bool stage_ends) {
  o << "# fedem reference curve\n"
    << "# source: fedem's own run (computed by fedem, not points digitised from the paper)\n"
    << "# curve: y = " << with_units(y) << " against x = " << with_units(x) << "\n"
    << "# case: " << f.attribute("case_file") << "\n";
  o << "# resolution: " << (vm.count("resolution") ? vm["resolution"].as<std::string>() + "; " : "")
    << static_cast<long>(f.summary("elements")) << " elements, " << static_cast<long>(f.summary("particles"))
    << " particles\n";
  if (vm.count("rerun")) {
    o << "# command: fedem-run " << vm["rerun"].as<std::string>() << "\n"
      << "# rerun: " << vm["rerun"].as<std::string>() << "\n";
  }
  o << "# commit: " << (vm.count("commit") ? vm["commit"].as<std::string>() : std::string("unknown")) << "\n"
    << "# fedem: " << f.attribute("fedem_version") << " (" << f.attribute("build_type") << ", " << f.attribute("compiler")
    << ")\n";
  const long processes = f.has_summary_attribute("processes") ? static_cast<long>(f.summary("processes")) : 1;
  o << "# run time: wall " << short_number(f.summary("wall_seconds")) << " s, CPU " << short_number(f.summary("cpu_seconds"))
    << " s" << (processes > 1 ? " (summed over " + std::to_string(processes) + " processes: the run was resumed)" : "") << ", " << static_cast<long>(f.summary("fe_steps")) << " FE steps, " << static_cast<long>(f.summary("de_steps"))
    << " DE steps, " << static_cast<long>(f.summary("stages")) << " stages"
    << (f.summary("converged") != 0.0 ? " (all converged)" : " (NOT all converged)") << "\n";
  o << "# points: " << points << (stage_ends ? " stage ends" : " records") << " of " << records << " records\n"
    << "# x: " << x.name << "\n# y: " << y.name << "\n";
  if (vm.count("from-stage")) o << "# from stage: " << vm["from-stage"].as<std::string>() << "\n";
  if (vm.count("note"))
    for (const std::string& n : vm["note"].as<std::vector<std::string>>()) o << "# note: " << n << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description visible(
      "Usage: fedem-reference OUT.h5 --x SERIES --y SERIES -o REF.csv [options]\n"
      "Writes the curve (x, y) recorded in a fedem-run output as a reference CSV for a case's\n"
      "references: list, with a header saying which run made it.\n"
      "Exit status: 0 written, 2 bad input (nothing written).\n\nOptions");
  std::string output, x_name, y_name, points = "stage-ends";
  visible.add_options()
      ("help,h", "print this help and exit")
      ("x", po::value<std::string>(&x_name), "series for x (e.g. clamp_strain)")
      ("y", po::value<std::string>(&y_name), "series for y (e.g. clamp_force_per_width)")
      ("output,o", po::value<std::string>(&output), "CSV file to write")
      ("points", po::value<std::string>(&points)->default_value(points),
       "stage-ends: the converged stage-end records only; all: every record")
      ("from-stage", po::value<std::string>(),
       "export only the records from the start of this stage (name) on; the case's reference then needs "
       "from_stage: NAME")
      ("rerun", po::value<std::string>(), "the fedem-run arguments that made the output (written as # command/# rerun)")
      ("commit", po::value<std::string>(), "source commit of the build that made the output")
      ("resolution", po::value<std::string>(), "what sets the run's resolution (free text)")
      ("note", po::value<std::vector<std::string>>()->composing(), "an extra header line (repeatable)")
      ("overwrite", "replace an existing CSV");
  po::options_description hidden;
  hidden.add_options()("input", po::value<std::string>(), "output file");
  po::options_description all;
  all.add(visible).add(hidden);
  po::positional_options_description positional;
  positional.add("input", 1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(all).positional(positional).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "fedem-reference: " << e.what() << "\n(try --help)\n";
    return 2;
  }
  if (vm.count("help")) {
    std::cout << visible << "\n";
    return 0;
  }
  try {
    if (!vm.count("input")) throw fedem::InputError("no output file given (try --help)");
    if (x_name.empty() || y_name.empty() || output.empty()) throw fedem::InputError("--x, --y and -o are required");
    if (points != "stage-ends" && points != "all")
      throw fedem::InputError("--points must be stage-ends or all, not '" + points + "'");
    if (std::filesystem::exists(output) && !vm.count("overwrite"))
      throw fedem::InputError(output + ": exists (use --overwrite to replace it)");
    const fedem::io::OutputFile f(vm["input"].as<std::string>());
    if (!f.has_summary()) throw fedem::InputError(f.path() + ": the run did not finish (no summary); not a reference");
    const fedem::io::OutputSeries x = f.series(x_name), y = f.series(y_name);
    if (x.values.size() != y.values.size()) throw fedem::InputError(f.path() + ": series of different lengths");
    const bool stage_ends = points == "stage-ends";
    int from_stage = 0;
    if (vm.count("from-stage")) {
      const std::string name = vm["from-stage"].as<std::string>();
      const std::vector<std::string> names = f.stage_names();
      const auto it = std::find(names.begin(), names.end(), name);
      if (it == names.end()) throw fedem::InputError(f.path() + ": no finished stage named '" + name + "' (--from-stage)");
      from_stage = static_cast<int>(it - names.begin());
    }
    std::vector<std::size_t> rows;
    if (stage_ends || from_stage > 0) {
      rows = fedem::io::reference_rows(f.series("stage").values, stage_ends, from_stage);
    } else {
      for (std::size_t i = 0; i < x.values.size(); ++i) rows.push_back(i);
    }
    if (rows.size() < 2) throw fedem::InputError(f.path() + ": fewer than two points to write");
    // Written to a temporary name first: a failed export leaves no partial reference.
    const std::string tmp = output + ".tmp";
    {
      std::ofstream o(tmp);
      if (!o) throw fedem::Error("cannot write " + tmp);
      write_header(o, f, x, y, vm, rows.size(), x.values.size(), stage_ends);
      o << x.name << "," << y.name << "\n";
      for (std::size_t r : rows) o << number(x.values[r]) << "," << number(y.values[r]) << "\n";
      if (!o) throw fedem::Error("cannot write " + tmp);
    }
    std::filesystem::rename(tmp, output);
    return 0;
  } catch (const fedem::InputError& e) {
    std::cerr << "fedem-reference: input error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fedem-reference: error: " << e.what() << "\n";
    return 1;
  }
}
