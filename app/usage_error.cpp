#include "usage_error.h"

#include <covariant/util/nearest_name.h>

#include <vector>

namespace covariant {

namespace {

std::vector<std::string> commandNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(command->get_name());
  return names;
}

std::vector<std::string> optionNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::Option* option : app.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
    for (const std::string& name : option->get_snames()) names.push_back("-" + name);
  }
  return names;
}

// The command the parse reached: the last subcommand chosen, or the program itself.
const CLI::App& chosenCommand(const CLI::App& app) {
  const CLI::App* command = &app;
  while (!command->get_subcommands().empty()) command = command->get_subcommands().back();
  return *command;
}

std::string place(const CLI::App& command) {
  return command.get_parent() ? command.get_name() + ": " : std::string();
}

std::string helpCommand(const CLI::App& command) {
  return command.get_parent() ? "covariant " + command.get_name() + " --help" : "covariant --help";
}

// "--sp=4" names the option "--sp".
std::string optionOf(const std::string& argument) {
  return argument.substr(0, argument.find('='));
}

}  // namespace

std::string usageErrorMessage(const CLI::App& app, const CLI::ParseError& error) {
  const CLI::App& command = chosenCommand(app);
  for (const std::string& argument : command.remaining())
    if (argument.size() > 1 && argument[0] == '-')
      return place(command) + "unknown option '" + optionOf(argument) + "' " +
             nameHint(optionOf(argument), optionNames(command));
  if (&command == &app && !app.remaining().empty())
    return "unknown command '" + app.remaining().front() + "' " +
           nameHint(app.remaining().front(), commandNames(app));
  if (&command == &app && app.get_subcommands().empty())
    return "a command is required: " + listNames(commandNames(app)) + " (see " + helpCommand(app) +
           ")";
  // The options' own checks (common_options.h) name the option and the value: enough alone.
  if (dynamic_cast<const CLI::ValidationError*>(&error)) return place(command) + error.what();
  return place(command) + error.what() + " (see " + helpCommand(command) + ")";
}

}  // namespace covariant
