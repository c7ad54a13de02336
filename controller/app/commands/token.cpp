// hestia token: the bearer tokens of `hestia serve` (serve/tokens.hpp).
#include <CLI/CLI.hpp>
#include <iostream>

#include "command.hpp"
#include "serve/tokens.hpp"
#include "subcommand.hpp"
#include "text_width.hpp"
#include "time_text.hpp"

namespace hestia::controller::commands::token {
namespace {

namespace sv = controller::serve;

struct TokenArgs {
  KbOptions kb;
  std::string name, role;
  CLI::App *create = nullptr, *list = nullptr, *revoke = nullptr;
};

int cmd_token(const TokenArgs& a, std::ostream& out, std::ostream& err) {
  Command c(a.kb, out, err);
  const bool writes = !a.list->parsed();
  kb::KnowledgeBase& kb = c.kb(writes);
  if (!kb.store()) {  // list, and no state file yet: no tokens either
    if (c.json_mode()) out << json{{"tokens", json::array()}}.dump() << "\n";
    else out << "no tokens\n";
    return kOk;
  }
  sv::TokenStore tokens(sv::TokenStore::beside(kb.store()->path()));
  if (a.create->parsed()) {
    const auto role = sv::role_from_name(a.role);  // CLI11 checked it
    const std::string t = tokens.create(a.name, role.value_or(sv::Role::Viewer), kb::KnowledgeBase::now());
    if (c.json_mode()) {
      out << json{{"name", a.name}, {"role", a.role}, {"token", t}}.dump() << "\n";
    } else {
      out << t << "\n";
      err << "hestia: token '" << a.name << "' (" << a.role << ") created; it is shown only this once, "
          << "only its hash is kept in " << tokens.path().string() << "\n";
    }
    return kOk;
  }
  if (a.revoke->parsed()) {
    tokens.revoke(a.name);
    if (c.json_mode()) out << json{{"revoked", a.name}}.dump() << "\n";
    else out << "revoked token '" << a.name << "'\n";
    return kOk;
  }
  const auto all = tokens.list();
  if (c.json_mode()) {
    json list = json::array();
    for (const auto& t : all)
      list.push_back({{"name", t.name}, {"role", sv::role_name(t.role)}, {"created", time_json(t.created)}});
    out << json{{"tokens", list}}.dump() << "\n";
    return kOk;
  }
  if (all.empty()) out << "no tokens\n";
  for (const auto& t : all)
    out << pad(t.name, 24) << pad(sv::role_name(t.role), 11) << iso_time(t.created) << "\n";
  return kOk;
}

}  // namespace

Registered add(CLI::App& cmd) {
  auto a = std::make_shared<TokenArgs>();
  cmd.require_subcommand(1, 1);
  a->create = cmd.add_subcommand("create", "Make a token; it is printed once, only its hash is kept");
  a->create->add_option("NAME", a->name, "who holds it, e.g. tablet")->required();
  a->create->add_option("--role", a->role, "viewer (reads), robot (also changes doors), caretaker (everything)")
      ->required()
      ->check(CLI::IsMember({"viewer", "robot", "caretaker"}));
  add_kb_options(a->create, a->kb);
  a->list = cmd.add_subcommand("list", "Names, roles and creation times (never the tokens)");
  add_kb_options(a->list, a->kb);
  a->revoke = cmd.add_subcommand("revoke", "Remove a token: requests with it get 401 from then on");
  a->revoke->add_option("NAME", a->name, "the token's name")->required();
  add_kb_options(a->revoke, a->kb);
  cmd.footer("Tokens live beside the state file, in <state>.tokens.\n"
             "Example: hestia token create tablet --role caretaker --state /tmp/state.db");
  return {[a](std::ostream& out, std::ostream& err) { return cmd_token(*a, out, err); }, {}, a};
}

}  // namespace hestia::controller::commands::token
