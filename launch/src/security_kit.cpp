#include "swarm/launch/security_kit.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "swarm/app/console.hpp"
#include "swarm/app/exit_code.hpp"
#include "swarm/app/tool.hpp"
#include "swarm/dds/security.hpp"
#include "swarm/netlab/kernel_impairment.hpp"

namespace swarm::launch {

namespace {

namespace fs = std::filesystem;

constexpr const char* kCurve = "prime256v1";  // ECDSA P-256: what PKI-DH takes besides RSA-2048
constexpr const char* kDays = "7";

/// Runs `openssl ARGS` (app::runTool) with its output appended to dir/openssl.log; fails naming the command.
core::Status openssl(const std::string& dir, const std::vector<std::string>& args) {
    std::vector<std::string> argv = {"openssl"};
    argv.insert(argv.end(), args.begin(), args.end());
    const app::ToolResult r = app::runTool(argv);
    std::ofstream(fs::path(dir) / "openssl.log", std::ios::app) << "$ " << app::commandLine(argv) << "\n"
                                                                << r.output;
    if (r.status != 0) {
        return core::Error{app::commandLine(argv) + " failed" +
                           (r.status == 127 ? " (is openssl installed? apt-get install openssl)" : "") +
                           ": " + r.output};
    }
    return {};
}

core::Status writePrivate(const std::string& path, const std::string& text) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0) {
        return core::Error{path + ": cannot create it"};
    }
    const bool whole = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
    ::close(fd);
    return whole ? core::Status() : core::Status(core::Error{path + ": write failed"});
}

/// Signs `xml` with the CA as S/MIME (what Access-Permissions reads) into `out`.
core::Status signWithCa(const std::string& dir, const std::string& xml, const std::string& out) {
    const std::string unsigned_ = out + ".xml";
    if (auto w = writePrivate(unsigned_, xml); !w) {
        return w;
    }
    auto signedOk =
        openssl(dir, {"smime", "-sign", "-text", "-in", unsigned_, "-out", out, "-signer",
                      dds::caCertificatePath(dir), "-inkey", (fs::path(dir) / "ca.key").string()});
    fs::remove(unsigned_);
    return signedOk;
}

}  // namespace

core::Status addIdentity(const std::string& dir, int domain, const std::string& identity) {
    const auto role = dds::roleOf(identity);
    if (!role) {
        return core::Error{"\"" + identity + "\" is no process of a run (world, monitor, agent or agent-N)"};
    }
    const std::string key = dds::privateKeyPath(dir, identity);
    const std::string request = (fs::path(dir) / (identity + ".csr")).string();
    for (const auto& args : std::vector<std::vector<std::string>>{
             {"ecparam", "-name", kCurve, "-genkey", "-noout", "-out", key},
             {"req", "-new", "-key", key, "-subj", dds::opensslSubject(identity), "-out", request},
             {"x509", "-req", "-in", request, "-CA", dds::caCertificatePath(dir), "-CAkey",
              (fs::path(dir) / "ca.key").string(), "-CAcreateserial", "-days", kDays, "-out",
              dds::certificatePath(dir, identity)}}) {
        if (auto made = openssl(dir, args); !made) {
            return made;
        }
    }
    fs::remove(request);
    return signWithCa(dir, dds::permissionsXml(identity, *role, domain), dds::permissionsPath(dir, identity));
}

core::Status makeSecurityKit(const std::string& dir, int domain, const std::vector<std::string>& identities) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || ::chmod(dir.c_str(), 0700) != 0) {
        return core::Error{dir + ": cannot make the keys directory"};
    }
    // Every file openssl writes is private to us, the keys first of all.
    const mode_t before = ::umask(077);
    auto made = [&]() -> core::Status {
        const std::string caKey = (fs::path(dir) / "ca.key").string();
        if (auto r = openssl(dir, {"ecparam", "-name", kCurve, "-genkey", "-noout", "-out", caKey}); !r) {
            return r;
        }
        if (auto r = openssl(
                dir, {"req", "-x509", "-new", "-key", caKey, "-subj", "/O=swarm-dvf/CN=swarm-dvf run CA",
                      "-days", kDays, "-out", dds::caCertificatePath(dir)});
            !r) {
            return r;
        }
        if (auto r = signWithCa(dir, dds::governanceXml(domain), dds::governancePath(dir)); !r) {
            return r;
        }
        for (const std::string& identity : identities) {
            if (auto r = addIdentity(dir, domain, identity); !r) {
                return r;
            }
        }
        return {};
    }();
    ::umask(before);
    return made;
}

namespace {

/// DIR/FOLDER with the CA's certificate, the governance and `identities`' keys, certificates and
/// permissions, copied from the kit in `kit`: what one kind of process is given, and no more (the CA's key
/// stays in the kit).
core::Status handOut(const std::string& kit, const std::string& folder,
                     const std::vector<std::string>& identities) {
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec || ::chmod(folder.c_str(), 0700) != 0) {
        return core::Error{folder + ": cannot make it"};
    }
    std::vector<std::string> files = {dds::caCertificatePath(kit), dds::governancePath(kit)};
    for (const std::string& identity : identities) {
        files.insert(files.end(), {dds::privateKeyPath(kit, identity), dds::certificatePath(kit, identity),
                                   dds::permissionsPath(kit, identity)});
    }
    for (const std::string& file : files) {
        fs::copy_file(file, fs::path(folder) / fs::path(file).filename(),
                      fs::copy_options::overwrite_existing, ec);
        if (ec) {
            return core::Error{file + ": cannot copy it to " + folder + ": " + ec.message()};
        }
    }
    return {};
}

}  // namespace

int runKeys(const KeysOptions& options) {
    const fs::path dir(options.dir);
    const std::string kit = (dir / "ca").string();
    if (fs::exists(dir / "ca")) {
        app::complain("swarm keys: " + options.dir +
                      " holds keys already; a run's CA is made once (remove the folder for new keys)");
        return app::kExitBadInput;
    }
    std::vector<std::string> agents = {"agent"};
    for (int i = 0; i < options.agents; ++i) {
        agents.push_back("agent-" + std::to_string(i));
    }
    std::vector<std::string> identities = {"world", "monitor"};
    identities.insert(identities.end(), agents.begin(), agents.end());
    auto made = makeSecurityKit(kit, options.domain, identities);
    if (made && ::chmod(options.dir.c_str(), 0700) != 0) {
        made = core::Error{options.dir + ": cannot make it private"};
    }
    for (const auto& [folder, given] : std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"world", {"world"}}, {"monitor", {"monitor"}}, {"agent", agents}}) {
        if (made) {
            made = handOut(kit, (dir / folder).string(), given);
        }
    }
    if (!made) {
        app::complain("swarm keys: " + made.error());
        return app::kExitFailure;
    }
    const std::string where = fs::absolute(dir).string();
    const std::string agentIdentities =
        options.agents > 0 ? "agent and agent-0 .. agent-" + std::to_string(options.agents - 1) : "agent";
    app::tellf(
        "swarm keys: for DDS domain %d in %s: a CA (ca/, with its private key: keep it to yourself) and one\n"
        "  folder per kind of process with only its own keys: world/, monitor/, agent/ (%s)\n"
        "  container swarm: SWARM_KEYS=%s SWARM_DOMAIN=%d docker-compose -f docker/compose.yml up ...\n"
        "  by hand: --security-dir %s/world (monitor, agent; an agent without --id: --security-identity "
        "agent)\n",
        options.domain, where.c_str(), agentIdentities.c_str(), where.c_str(), options.domain, where.c_str());
    return app::kExitOk;
}

}  // namespace swarm::launch
