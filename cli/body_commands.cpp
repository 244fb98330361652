// `motionwave body list|show|import|export`: the body models in the library.
#include <CLI/CLI.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "body/body_model.h"
#include "cli/commands.h"
#include "cli/context.h"
#include "cli/output_file.h"
#include "motion/motion_file.h"
#include "workflow/motion_encoding.h"

namespace mw::cli {
namespace {

struct BodyOptions {
  std::string name;
  std::filesystem::path file;
  std::string licence;
  std::string credit;
  std::filesystem::path out;
  bool force = false;
};

nlohmann::ordered_json body_json(const BodyRecord& body, bool with_joints) {
  nlohmann::ordered_json document = {
      {"name", body.name},  {"licence", body.licence}, {"credit", body.credit},   {"joints", body.joint_names.size()},
      {"bytes", body.size}, {"sha256", body.sha256},   {"shipped", body.shipped}, {"created_at", body.created_at}};
  if (with_joints) document["joint_names"] = body.joint_names;
  return document;
}

int run_list(const Context& context) {
  auto library = context.open_library(OpenMode::ReadOnly);
  if (!library) return kExitFailure;
  auto bodies = library->list_bodies();
  if (!bodies) {
    context.error(bodies.error().message);
    return kExitFailure;
  }
  if (context.json) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const BodyRecord& body : *bodies) list.push_back(body_json(body, false));
    context.print_json({{"bodies", list}});
    return kExitOk;
  }
  for (const BodyRecord& body : *bodies) {
    *context.out << body.name << "  " << body.licence << "  " << body.joint_names.size() << " joints  " << body.size
                 << " bytes" << (body.shipped ? "  (shipped)" : "") << '\n';
    if (!body.credit.empty()) *context.out << "  credit: " << body.credit << '\n';
  }
  if (bodies->empty()) *context.out << "no bodies (motionwave body import FILE.glb --name N --licence L adds one)\n";
  return kExitOk;
}

int run_show(const Context& context, const BodyOptions& options) {
  auto library = context.open_library(OpenMode::ReadOnly);
  if (!library) return kExitFailure;
  auto body = library->get_body(options.name);
  if (!body) {
    context.error(body.error().message);
    return kExitFailure;
  }
  if (context.json) {
    context.print_json(body_json(*body, true));
    return kExitOk;
  }
  std::ostream& out = *context.out;
  out << "body " << body->name << (body->shipped ? " (shipped)" : "") << '\n'
      << "  licence: " << body->licence << '\n'
      << "  credit: " << (body->credit.empty() ? "none required" : body->credit) << '\n'
      << "  glb: " << body->size << " bytes, sha256 " << body->sha256 << '\n'
      << "  joints (" << body->joint_names.size() << "):";
  for (const std::string& joint : body->joint_names) out << ' ' << joint;
  out << "\n  added: " << body->created_at << '\n';
  return kExitOk;
}

int run_import(const Context& context, const BodyOptions& options) {
  auto bytes = read_file_bytes(options.file);
  if (!bytes) {
    context.error(bytes.error().message);
    return kExitFailure;
  }
  auto check = check_body_glb(*bytes, options.file.string());
  if (!check) {
    context.error(check.error().message);
    return kExitFailure;
  }
  auto library = context.open_library(OpenMode::MustExist);
  if (!library) return kExitFailure;
  BodySpec spec{options.name, std::move(*bytes), options.licence, options.credit, check->joint_names};
  auto id = library->add_body(spec);
  if (!id) {
    context.error(id.error().message);
    return kExitFailure;
  }
  if (context.json) {
    context.print_json({{"body", options.name},
                        {"joints", check->joint_names.size()},
                        {"vertices", check->vertex_count},
                        {"bytes", spec.glb.size()}});
  } else {
    *context.out << "Added body " << options.name << " (" << check->joint_names.size() << " joints, "
                 << check->vertex_count << " vertices, " << spec.glb.size() << " bytes)\n";
  }
  return kExitOk;
}

int run_export(const Context& context, const BodyOptions& options) {
  auto library = context.open_library(OpenMode::ReadOnly);
  if (!library) return kExitFailure;
  auto body = library->get_body(options.name);
  auto glb = body ? library->body_glb(options.name) : Result<std::string>(body.error());
  if (!glb) {
    context.error(glb.error().message);
    return kExitFailure;
  }
  if (Status status = write_output(context, options.out, options.force, *glb); !status) {
    context.error(status.error().message);
    return kExitFailure;
  }
  if (options.out == "-") {
    // The GLB went to standard output; say nothing more there.
    *context.err << "Wrote body " << body->name << " (" << glb->size() << " bytes) to standard output\n";
  } else if (context.json) {
    context.print_json({{"body", body->name},
                        {"out", options.out.string()},
                        {"bytes", glb->size()},
                        {"licence", body->licence},
                        {"credit", body->credit}});
  } else {
    *context.out << "Wrote body " << body->name << " (" << glb->size() << " bytes, " << body->licence << ") to "
                 << options.out.string() << '\n';
    if (!body->credit.empty()) *context.out << "credit: " << body->credit << '\n';
  }
  return kExitOk;
}

}  // namespace

void add_body_commands(CLI::App& app, Context& context, Commands& commands) {
  auto options = std::make_shared<BodyOptions>();
  CLI::App* body = app.add_subcommand("body", "Body models in the library (list, show, import, export)");
  body->require_subcommand(1);
  body->footer(
      "Examples:\n"
      "  motionwave body list\n"
      "  motionwave body show skeleton\n"
      "  motionwave body import robot.glb --name robot --licence \"CC0 1.0\"\n"
      "  motionwave body export female --out female.glb");

  CLI::App* list = body->add_subcommand("list", "List the body models");
  commands.push_back({list, [&context] { return run_list(context); }});

  CLI::App* show = body->add_subcommand("show", "Show one body: licence, credit line, joints");
  show->add_option("name", options->name, "The body's name")->required();
  commands.push_back({show, [&context, options] { return run_show(context, *options); }});

  CLI::App* import = body->add_subcommand("import", "Add a GLB whose skin has the standard joint names");
  import->add_option("file", options->file, "The .glb file")->required()->type_name("FILE.glb");
  import->add_option("--name", options->name, "The body's name in the library")->required();
  import->add_option("--licence", options->licence, "Its licence, e.g. \"CC0 1.0\"")->required();
  import->add_option("--credit", options->credit, "A credit line to show wherever it appears");
  commands.push_back({import, [&context, options] { return run_import(context, *options); }});

  CLI::App* exporter = body->add_subcommand("export", "Write a body's GLB as stored");
  exporter->add_option("name", options->name, "The body's name")->required();
  exporter->add_option("--out,-o", options->out, "The file to write (- for standard output)")
      ->required()
      ->type_name("FILE.glb");
  add_force_flag(exporter, options->force);
  commands.push_back({exporter, [&context, options] { return run_export(context, *options); }});
}

}  // namespace mw::cli
