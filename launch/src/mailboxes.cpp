#include "swarm/launch/mailboxes.hpp"

#include <cstdint>
#include <iostream>

#include "swarm/app/exit_code.hpp"
#include "swarm/dds/mailbox.hpp"

namespace swarm::launch {

int runMailboxes() {
    std::uint64_t posted = 0;
    std::uint64_t refused = 0;
    const auto all = dds::mailboxesOnThisHost();
    for (const dds::MailboxCounts& m : all) {
        std::cout << m.name << ": " << m.posted << " datagrams posted, " << m.refusedFull
                  << " refused full\n";
        posted += m.posted;
        refused += m.refusedFull;
    }
    std::cout << "total: " << all.size() << " mailboxes, " << posted << " datagrams posted, " << refused
              << " refused full\n";
    return app::kExitOk;
}

}  // namespace swarm::launch
