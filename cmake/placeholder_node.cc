// Placeholder entry point for a node whose logic has not landed yet. It documents the node's
// role through --help and refuses to run (exit code 2), so nothing pretends to work.
#include <CLI/CLI.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  CLI::App app{HPP_NODE_ROLE, HPP_NODE_NAME};
  CLI11_PARSE(app, argc, argv);
  std::fprintf(stderr, "%s: this node's control logic arrives with issue %s; nothing was run.\n",
               HPP_NODE_NAME, HPP_NODE_ISSUE);
  return 2;
}
