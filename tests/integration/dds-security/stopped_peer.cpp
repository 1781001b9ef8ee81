// A secured participant that stops itself (SIGSTOP) as soon as it exists: its announcement is out,
// it answers no handshake. What a peer stuck in Fast DDS 2.9.1's handshake race looks like from
// the other side. Usage: stopped_peer CERTS_DIR PAD SERVICE DOMAIN
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <mmeloc/dds/participant.hpp>
#include <mmeloc/dds/profiles.hpp>
#include <string>
#include <thread>

#include <unistd.h>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s CERTS_DIR PAD SERVICE DOMAIN\n", argv[0]);
    return 2;
  }
  namespace mdds = mmeloc::dds;
  const std::string pad = argv[2], service = argv[3];
  mdds::Participant participant(
      {.qos_file = mdds::shipped_qos_file(),
       .profile = std::string(mdds::profiles::kParticipantLocal),
       .domain_id = std::atoi(argv[4]),
       .name = pad + "/" + service,
       .security = mdds::SecurityFiles::in_directory(argv[1], pad, service)});
  std::raise(SIGSTOP);
  for (;;) pause();  // until killed
}
