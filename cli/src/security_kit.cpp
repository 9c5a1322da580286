#include "swarm/cli/security_kit.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "swarm/cli/kernel_impairment.hpp"
#include "swarm/dds/security.hpp"

namespace swarm::cli {

namespace {

namespace fs = std::filesystem;

constexpr const char* kCurve = "prime256v1";  // ECDSA P-256: what PKI-DH takes besides RSA-2048
constexpr const char* kDays = "7";

/// Runs `openssl ARGS` (runTool) with its output appended to dir/openssl.log; fails naming the command.
core::Result<bool> openssl(const std::string& dir, const std::vector<std::string>& args) {
    std::vector<std::string> argv = {"openssl"};
    argv.insert(argv.end(), args.begin(), args.end());
    const ToolResult r = runTool(argv);
    std::ofstream(fs::path(dir) / "openssl.log", std::ios::app) << "$ " << commandLine(argv) << "\n"
                                                                << r.output;
    if (r.status != 0) {
        return core::Error{commandLine(argv) + " failed" +
                           (r.status == 127 ? " (is openssl installed? apt-get install openssl)" : "") +
                           ": " + r.output};
    }
    return true;
}

core::Result<bool> writePrivate(const std::string& path, const std::string& text) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0) {
        return core::Error{path + ": cannot create it"};
    }
    const bool whole = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
    ::close(fd);
    return whole ? core::Result<bool>(true) : core::Error{path + ": write failed"};
}

/// Signs `xml` with the CA as S/MIME (what Access-Permissions reads) into `out`.
core::Result<bool> signWithCa(const std::string& dir, const std::string& xml, const std::string& out) {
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

core::Result<bool> addIdentity(const std::string& dir, int domain, const std::string& identity) {
    const auto role = dds::roleOf(identity);
    if (!role) {
        return core::Error{"\"" + identity + "\" is no process of a run (world, monitor or agent-N)"};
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

core::Result<bool> makeSecurityKit(const std::string& dir, int domain,
                                   const std::vector<std::string>& identities) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || ::chmod(dir.c_str(), 0700) != 0) {
        return core::Error{dir + ": cannot make the keys directory"};
    }
    // Every file openssl writes is private to us, the keys first of all.
    const mode_t before = ::umask(077);
    auto made = [&]() -> core::Result<bool> {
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
        return true;
    }();
    ::umask(before);
    return made;
}

}  // namespace swarm::cli
