// A single-node Slurm cluster on localhost for the duration of a test, from Debian's slurm-wlm
// and munge: munged (as user munge, its own key, a socket under /run/munge), slurmctld and
// `slurmd -N localhost`, with a generated slurm.conf; state, spool, pid files and logs live in
// the fixture's folder. The daemons run in the foreground as our children and are stopped by
// PID (SIGTERM, then SIGKILL after a timeout).
#pragma once

#include <netinet/in.h>
#include <pwd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/cli/process.hpp"

namespace fg::testing {

class SlurmCluster {
 public:
  // The absolute path of `program` on PATH or in the sbin folders, or "".
  static std::string find_program(const std::string& program) {
    std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
    path += ":/usr/sbin:/sbin:/usr/bin:/bin";
    std::istringstream folders(path);
    std::string folder;
    while (std::getline(folders, folder, ':'))
      if (!folder.empty() && access((folder + "/" + program).c_str(), X_OK) == 0)
        return folder + "/" + program;
    return "";
  }

  // "" if this machine can start the cluster, else exactly what is missing.
  static std::string missing_requirements() {
    std::string missing;
    if (getuid() != 0) missing += "root (munged runs as user munge, slurmd as root); ";
    for (const char* program :
         {"munged", "slurmctld", "slurmd", "sbatch", "squeue", "sinfo", "scancel", "setpriv"})
      if (find_program(program).empty())
        missing += std::string(program) + " (" +
                   (std::string(program) == "munged"    ? "Debian package munge"
                    : std::string(program) == "setpriv" ? "Debian package util-linux"
                                                        : "Debian package slurm-wlm") +
                   "); ";
    if (!getpwnam("munge")) missing += "the user munge (Debian package munge); ";
    if (missing.empty()) return "";
    return "a local Slurm cluster needs " + missing.substr(0, missing.size() - 2);
  }

  explicit SlurmCluster(std::filesystem::path dir) : dir_(std::move(dir)) {
    stepds_before_ = processes_named("slurmstepd").size();
    try {
      start();
    } catch (...) {
      stop();
      throw;
    }
  }
  ~SlurmCluster() { stop(); }
  SlurmCluster(const SlurmCluster&) = delete;
  SlurmCluster& operator=(const SlurmCluster&) = delete;

  // SLURM_CONF for the client commands (sbatch, squeue, sinfo) and everything they start.
  std::map<std::string, std::string> env() const { return {{"SLURM_CONF", conf_.string()}}; }
  const std::filesystem::path& conf() const { return conf_; }

  // Stops slurmd, slurmctld and munged by PID; true if SIGTERM was enough for each.
  bool stop() {
    // A finished job's slurmstepd lingers a moment after the job left the queue; let it end
    // on its own rather than orphan it by stopping slurmd under it.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(15);
    while (slurmd_ > 0 && processes_named("slurmstepd").size() > stepds_before_ &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    bool clean = true;
    for (pid_t* pid : {&slurmd_, &slurmctld_, &munged_}) {
      if (*pid > 0) clean = stop_process(*pid, std::chrono::seconds(15)) && clean;
      *pid = -1;
    }
    std::error_code ec;
    for (const char* suffix : {"", ".lock"}) std::filesystem::remove(socket_.string() + suffix, ec);
    return clean;
  }

  // What of ours is still running: daemons naming our slurm.conf or munge socket, job steps
  // beyond those that existed before the cluster started.
  std::vector<std::string> leftovers() const {
    std::vector<std::string> left;
    for (const pid_t pid : processes_mentioning(dir_.string()))
      left.push_back(std::to_string(pid) + " " + command_line(pid));
    for (const pid_t pid : processes_mentioning(socket_.string()))
      left.push_back(std::to_string(pid) + " " + command_line(pid));
    const std::vector<pid_t> stepds = processes_named("slurmstepd");
    if (stepds.size() > stepds_before_)
      for (const pid_t pid : stepds) left.push_back(std::to_string(pid) + " slurmstepd");
    return left;
  }

  // The daemons' logs, for failure messages.
  std::string logs() const {
    std::string text;
    for (const char* name : {"munge/munged.log", "munged.out", "slurmctld.log", "slurmctld.out",
                             "slurmd.log", "slurmd.out"})
      if (std::filesystem::exists(dir_ / name))
        text += "--- " + std::string(name) + "\n" + read_text(dir_ / name) + "\n";
    return text;
  }

 private:
  static int free_port() {
    const int fd = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t size = sizeof address;
    bind(fd, reinterpret_cast<sockaddr*>(&address), size);
    getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size);
    close(fd);
    return ntohs(address.sin_port);
  }

  template <class Ready>
  void wait_for(const std::string& what, Ready ready) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!ready()) {
      if (std::chrono::steady_clock::now() > deadline)
        throw std::runtime_error("the local Slurm cluster did not come up: " + what + "\n" +
                                 logs());
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  }

  pid_t start_daemon(std::vector<std::string> argv, const char* name) {
    const pid_t pid = start_process(std::move(argv), dir_ / (std::string(name) + ".out"), env());
    if (pid <= 0) throw std::runtime_error(std::string("cannot start ") + name);
    return pid;
  }

  void start() {
    namespace fs = std::filesystem;
    const passwd* munge = getpwnam("munge");
    const uid_t munge_uid = munge->pw_uid;
    const gid_t munge_gid = munge->pw_gid;

    // munged insists on a key only its user can read, in a folder only its user can write.
    fs::create_directories(dir_ / "munge");
    fs::permissions(dir_, fs::perms(0755));
    {
      std::random_device random;
      std::ofstream key(dir_ / "munge" / "munge.key", std::ios::binary);
      for (int i = 0; i < 1024; ++i) key.put(static_cast<char>(random() & 0xFF));
    }
    fs::permissions(dir_ / "munge" / "munge.key", fs::perms(0400));
    fs::permissions(dir_ / "munge", fs::perms(0700));
    for (const fs::path& p : {dir_ / "munge", dir_ / "munge" / "munge.key"})
      if (chown(p.c_str(), munge_uid, munge_gid) != 0)
        throw std::runtime_error("cannot chown " + p.string() + " to munge");
    if (!fs::exists("/run/munge")) {
      fs::create_directories("/run/munge");
      fs::permissions("/run/munge", fs::perms(0755));
      if (chown("/run/munge", munge_uid, munge_gid) != 0)
        throw std::runtime_error("cannot chown /run/munge to munge");
    }
    socket_ = "/run/munge/facegraph-test-" + std::to_string(getpid()) + ".socket";
    const fs::path m = dir_ / "munge";
    munged_ = start_daemon(
        {find_program("setpriv"), "--reuid=munge", "--regid=munge", "--clear-groups",
         find_program("munged"), "--foreground", "--socket=" + socket_.string(),
         "--key-file=" + (m / "munge.key").string(), "--log-file=" + (m / "munged.log").string(),
         "--pid-file=" + (m / "munged.pid").string(),
         "--seed-file=" + (m / "munged.seed").string()},
        "munged");
    wait_for("munged made no socket " + socket_.string(), [&] { return fs::exists(socket_); });

    // RealMemory must not exceed what slurmd finds, or it drains the node.
    long memory_mb = 1024;
    std::ifstream meminfo("/proc/meminfo");
    for (std::string key; meminfo >> key;) {
      long kb = 0;
      meminfo >> kb;
      if (key == "MemTotal:") memory_mb = kb / 1024 * 8 / 10;
      meminfo.ignore(64, '\n');
    }
    const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
    fs::create_directories(dir_ / "state");
    fs::create_directories(dir_ / "spool");
    conf_ = dir_ / "slurm.conf";
    std::ofstream conf(conf_);
    conf << "ClusterName=facegraphtest\n"
         << "SlurmctldHost=localhost\n"
         << "SlurmUser=root\n"
         << "SlurmctldPort=" << free_port() << "\n"
         << "SlurmdPort=" << free_port() << "\n"
         << "AuthType=auth/munge\n"
         << "AuthInfo=socket=" << socket_.string() << "\n"
         << "StateSaveLocation=" << (dir_ / "state").string() << "\n"
         << "SlurmdSpoolDir=" << (dir_ / "spool").string() << "\n"
         << "SlurmctldPidFile=" << (dir_ / "slurmctld.pid").string() << "\n"
         << "SlurmdPidFile=" << (dir_ / "slurmd.pid").string() << "\n"
         << "SlurmctldLogFile=" << (dir_ / "slurmctld.log").string() << "\n"
         << "SlurmdLogFile=" << (dir_ / "slurmd.log").string() << "\n"
         << "ProctrackType=proctrack/linuxproc\n"
         << "TaskPlugin=task/none\n"
         << "SelectType=select/cons_tres\n"
         << "SelectTypeParameters=CR_Core_Memory\n"
         << "AccountingStorageType=accounting_storage/none\n"
         << "JobAcctGatherType=jobacct_gather/none\n"
         << "JobCompType=jobcomp/none\n"
         << "MpiDefault=none\n"
         << "ReturnToService=2\n"
         << "MailProg=/bin/true\n"
         << "NodeName=localhost CPUs=" << cpus << " RealMemory=" << memory_mb << " State=UNKNOWN\n"
         << "PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP\n";
    conf.close();
    slurmctld_ = start_daemon({find_program("slurmctld"), "-D", "-f", conf_.string()}, "slurmctld");
    slurmd_ = start_daemon({find_program("slurmd"), "-D", "-N", "localhost", "-f", conf_.string()},
                           "slurmd");
    wait_for("sinfo never showed the node idle", [&] {
      const ProcessResult r =
          run_process({find_program("sinfo"), "-h", "-n", "localhost", "-o", "%t"}, env());
      return r.exit_code == 0 && r.out == "idle\n";
    });
  }

  std::filesystem::path dir_, conf_, socket_;
  pid_t munged_ = -1, slurmctld_ = -1, slurmd_ = -1;
  size_t stepds_before_ = 0;
};

}  // namespace fg::testing
