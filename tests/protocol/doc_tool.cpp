// rwp_protocol_doc            print the generated section of docs/protocol.md
// rwp_protocol_doc --update F rewrite the generated section of F in place
#include "doc_gen.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

int main(int argc, char** argv) {
    const std::string generated = rwp::protocol::doc::generate();
    if (argc == 3 && std::strcmp(argv[1], "--update") == 0) {
        std::ifstream in(argv[2]);
        if (!in) {
            std::cerr << "cannot read " << argv[2] << "\n";
            return 2;
        }
        std::stringstream ss;
        ss << in.rdbuf();
        std::string doc = ss.str();
        if (!rwp::protocol::doc::splice(doc, generated)) {
            std::cerr << argv[2] << ": generated-section markers not found\n";
            return 2;
        }
        std::ofstream out(argv[2]);
        out << doc;
        return out ? 0 : 2;
    }
    if (argc != 1) {
        std::cerr << "usage: rwp_protocol_doc [--update docs/protocol.md]\n";
        return 2;
    }
    std::cout << generated;
    return 0;
}
