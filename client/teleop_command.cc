// save teleop: a person drives the robot from the terminal — the Human baseline.
#include <poll.h>
#include <signal.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

#include "client/commands.h"
#include "client/episode.h"
#include "client/episode_setup.h"
#include "client/oracle.h"
#include "common/flags.h"

namespace save::client {
namespace {

enum class Key { kNone, kForward, kBackward, kLeft, kRight, kStop, kFaster, kSlower, kQuit };

/* The terminal in raw mode (no line buffering, no echo) while it lives. */
class RawTerminal {
 public:
  RawTerminal() {
    if (tcgetattr(STDIN_FILENO, &saved_) != 0) return;
    termios raw = saved_;
    raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);   // ISIG stays: Ctrl-C still interrupts
    raw.c_cc[VMIN] = 0;
    raw.c_cc[VTIME] = 0;
    active_ = tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
  }
  ~RawTerminal() {
    if (active_) tcsetattr(STDIN_FILENO, TCSANOW, &saved_);
  }
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

  /* The next key pressed, or kNone when none is waiting. Arrows arrive as ESC [ A..D. */
  Key Read() {
    pollfd fd{STDIN_FILENO, POLLIN, 0};
    if (poll(&fd, 1, 0) <= 0) return Key::kNone;
    char c = 0;
    if (read(STDIN_FILENO, &c, 1) != 1) return Key::kNone;
    if (c == '\033') {
      // An arrow is ESC [ A..D; over a slow link its bytes may come apart: wait a little.
      char seq[2] = {0, 0};
      for (char& part : seq) {
        pollfd more{STDIN_FILENO, POLLIN, 0};
        if (poll(&more, 1, 50) <= 0 || read(STDIN_FILENO, &part, 1) != 1) return Key::kNone;
      }
      if (seq[0] != '[') return Key::kNone;
      switch (seq[1]) {
        case 'A': return Key::kForward;
        case 'B': return Key::kBackward;
        case 'C': return Key::kRight;
        case 'D': return Key::kLeft;
        default: return Key::kNone;
      }
    }
    return FromChar(c);
  }

  static Key FromChar(char c) {
    switch (c) {
      // (An arrow's tail "[A" cannot arrive alone: Read waits for a sequence's bytes.)
      case 'w': case 'W': return Key::kForward;
      case 's': case 'S': return Key::kBackward;
      case 'a': case 'A': return Key::kLeft;
      case 'd': case 'D': return Key::kRight;
      case ' ': case 'x': case 'X': return Key::kStop;
      case '+': case '=': return Key::kFaster;
      case '-': case '_': return Key::kSlower;
      case 'q': case 'Q': return Key::kQuit;
      default: return Key::kNone;
    }
  }

 private:
  termios saved_{};
  bool active_ = false;
};

/* One step of a --script: a key, then this much sim time before the next. */
struct ScriptStep {
  Key key = Key::kNone;
  double wait_s = 0.0;
};

/* "w:5,d:1.5,+,w:3,q": keys (w a s d x + - q, or up/down/left/right/stop/faster/slower/quit)
   each with an optional number of sim seconds to drive before the next. */
bool ParseScript(const std::string& text, std::vector<ScriptStep>* steps, std::string* error) {
  std::stringstream in(text);
  std::string token;
  while (std::getline(in, token, ',')) {
    if (token.empty()) continue;
    const size_t colon = token.find(':');
    const std::string name = token.substr(0, colon);
    ScriptStep step;
    if (name == "up") step.key = Key::kForward;
    else if (name == "down") step.key = Key::kBackward;
    else if (name == "left") step.key = Key::kLeft;
    else if (name == "right") step.key = Key::kRight;
    else if (name == "stop") step.key = Key::kStop;
    else if (name == "faster") step.key = Key::kFaster;
    else if (name == "slower") step.key = Key::kSlower;
    else if (name == "quit") step.key = Key::kQuit;
    else if (name.size() == 1) step.key = RawTerminal::FromChar(name[0]);
    if (step.key == Key::kNone) {
      *error = "unknown key '" + name + "' in '" + token + "'";
      return false;
    }
    if (colon != std::string::npos) {
      char* end = nullptr;
      step.wait_s = std::strtod(token.c_str() + colon + 1, &end);
      if (end == nullptr || *end != '\0' || !(step.wait_s >= 0.0 && step.wait_s <= 3600.0)) {
        *error = "'" + token + "': the time after ':' must be sim seconds in [0, 3600]";
        return false;
      }
    }
    steps->push_back(step);
  }
  if (steps->empty()) *error = "the script has no keys";
  return !steps->empty();
}

// Speeds: 0.12 m/s (the robot's limit) and 1 rad/s (half its limit, a steadier view)
// times the speed factor. Each 0.5 s tick is one Drive command, which ramps up and down
// within it (the simulator's acceleration limits): about 0.09 m/s and 0.5 rad/s
// effective at full speed.
constexpr double kMaxLinear = 0.12, kMaxAngular = 1.0, kTickS = 0.5, kCaptureEveryS = 1.0;

/* What the keys set: forward or back, the turn, the speed factor. */
struct DriveCommand {
  int forward = 0, turn = 0;   // -1, 0, +1
  double scale = 1.0;
  double linear() const { return forward * kMaxLinear * scale; }
  double angular() const { return turn * kMaxAngular * scale; }
  /* Applies one key; true when it is the quit key. */
  bool Apply(Key k) {
    switch (k) {
      case Key::kForward: forward = std::min(forward + 1, 1); break;
      case Key::kBackward: forward = std::max(forward - 1, -1); break;
      case Key::kLeft: turn = std::min(turn + 1, 1); break;
      case Key::kRight: turn = std::max(turn - 1, -1); break;
      case Key::kStop: forward = turn = 0; break;
      case Key::kFaster: scale = std::min(scale + 0.25, 1.0); break;
      case Key::kSlower: scale = std::max(scale - 0.25, 0.25); break;
      case Key::kQuit: return true;
      case Key::kNone: break;
    }
    return false;
  }
};

/* The keys of each tick: from the terminal, or the script's next step once its wait is
   over (a script that does not quit ends after its last step). */
class KeySource {
 public:
  KeySource(RawTerminal* terminal, const std::vector<ScriptStep>& script) : terminal_(terminal), script_(script) {}
  std::vector<Key> Next(double sim_time) {
    std::vector<Key> keys;
    if (terminal_ != nullptr) {
      for (Key k = terminal_->Read(); k != Key::kNone; k = terminal_->Read()) keys.push_back(k);
    } else if (sim_time >= wait_until_ - 1e-9) {
      if (index_ < script_.size()) {
        keys.push_back(script_[index_].key);
        wait_until_ = sim_time + script_[index_].wait_s;
        ++index_;
      } else {
        keys.push_back(Key::kQuit);
      }
    }
    return keys;
  }
  /* The tick's length: at most kTickS, the budget left, and (scripted) the wait left. */
  double TickS(double sim_time, double budget_sim_s) const {
    double dt = kTickS;
    if (budget_sim_s > 0) dt = std::min(dt, budget_sim_s - sim_time);
    if (terminal_ == nullptr) dt = std::min(dt, std::max(wait_until_ - sim_time, 0.01));
    return std::max(dt, 0.01);
  }

 private:
  RawTerminal* terminal_;
  const std::vector<ScriptStep>& script_;
  size_t index_ = 0;
  double wait_until_ = 0.0;
};

/* How a drive ended; an empty reason when a call failed. */
struct DriveEnd {
  std::string reason, detail;
};

/* Drives tick by tick until a stop request, the budget or the driver's quit: one Drive
   command per tick, a capture every sim second, paced to `speedup` times the wall clock
   at the keyboard. False when a call failed. */
bool DriveLoop(EpisodeRunner& runner, KeySource& keys, bool keyboard, double budget_sim_s, double speedup,
               DriveCommand& command, std::string& last_event, double sim_time,
               const std::function<void(const TimelineRow&)>& show, TimelineRow& last_row, DriveEnd* end) {
  double last_capture = sim_time;
  auto tick_start = std::chrono::steady_clock::now();
  while (true) {
    if (StopRequested()) {
      *end = {"INTERRUPTED", "stopped on request"};
      return true;
    }
    if (budget_sim_s > 0 && sim_time >= budget_sim_s) {
      *end = {"DONE_REASON_BUDGET_EXHAUSTED", "the sim-time budget ran out"};   // as save explore names it
      return true;
    }
    bool quit = false;
    for (const Key k : keys.Next(sim_time)) quit = command.Apply(k) || quit;
    if (quit) {
      *end = {"QUIT", "the driver quit"};
      return true;
    }
    // The clock runs whether the robot moves or not: the driver's time counts.
    v1::MotionResult motion;
    const double dt = keys.TickS(sim_time, budget_sim_s);
    if (!runner.Drive(command.linear(), command.angular(), dt, &motion)) return false;
    sim_time = motion.sim_time_s();
    if (motion.outcome() == v1::MOTION_OUTCOME_COLLISION) {
      // The command ends at the contact and the clock with it; the robot stops, so the
      // next tick's clock runs again.
      command.forward = command.turn = 0;
      last_event = "bump: " + motion.detail();
    } else if (command.forward != 0 || command.turn != 0) {
      last_event.clear();
    }
    if (sim_time - last_capture >= kCaptureEveryS - 1e-9) {
      last_capture = sim_time;
      if (!runner.Capture() || !runner.Measure(show)) return false;
    } else {
      show(last_row);
    }
    if (keyboard) {   // pace the sim clock to `speedup` times the wall clock
      tick_start += std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(dt / speedup));
      std::this_thread::sleep_until(tick_start);
      if (std::chrono::steady_clock::now() - tick_start > std::chrono::seconds(1)) tick_start = std::chrono::steady_clock::now();
    }
  }
}

}  // namespace

int RunTeleop(int argc, const char* const* argv) {
  EpisodeOptions options;
  options.strategy = "human";
  options.session_id = "teleop";
  std::string out, planner_address, sim_address, worlds_dir, oracle_cache, script_text;
  bool no_oracle = false;
  double budget_sim_s = 0.0, speedup = 1.0;
  FlagParser flags("save teleop",
                   "Drive the robot yourself from the terminal: the Human baseline of the paper. Every\n"
                   "sim second a capture is integrated into the planner's map and ORI is shown live;\n"
                   "the same files as save explore are written (strategy 'human'), and save benchmark\n"
                   "--human DIR includes them.\n\n"
                   "keys: w / up     forward (again: no change; s stops a forward motion)\n"
                   "      s / down   backward\n"
                   "      a / left   turn left      d / right   turn right (the opposite key stops a turn)\n"
                   "      space / x  stop           + / -       speed up / down (25 % steps)\n"
                   "      q          quit and write the files");
  flags.AddString("world", &options.world, "NAME|FILE", "world to drive in (required): a name, or a world file's path (as save explore)");
  flags.AddString("out", &out, "DIR", "where the files go (default runs/teleop-WORLD)");
  flags.AddString("planner", &planner_address, "HOST:PORT", "a running planner (default: start one)");
  flags.AddString("sim", &sim_address, "HOST:PORT", "a running simulator (default: start one)");
  flags.AddString("worlds", &worlds_dir, "DIR", "world directory (default: " + DefaultWorldsDir() + ")");
  flags.AddString("oracle-cache", &oracle_cache, "DIR", "visibility oracle cache (default: " + DefaultOracleCacheDir() + ")");
  flags.AddBool("no-oracle", &no_oracle, "skip the visibility oracle: ori_achievable is written as null");
  flags.AddDouble("budget-sim-s", &budget_sim_s, "S", "end after this much sim time (default: none)");
  flags.AddDouble("speedup", &speedup, "X", "sim seconds per wall second while driving (default 1: real time)");
  flags.AddString("script", &script_text, "KEYS",
                  "drive by a script instead of the keyboard, e.g. 'w:5,d:1.5,w:3,q' (key, then sim seconds)");
  EpisodeSetup setup;
  setup.command = "save teleop";
  setup.world_flags.Add(&flags);
  AddSecurityFlags(&flags, &setup.security);
  flags.SetEpilog("Example: save teleop --world prof_office --out runs/human/office1\n"
                  "Exit codes: 0 when the files were written, 1 when a server failed, 2 on a usage error.\n");
  if (const int code = flags.ParseOrExit(argc, argv, 2); code >= 0) return code;
  if (options.world.empty()) return flags.UsageError("--world is required");
  if (const std::string e = ResolveWorldFile(flags.WasSet("worlds"), sim_address, &options.world, &worlds_dir); !e.empty()) {
    return flags.UsageError(e);
  }
  if (out.empty()) out = "runs/teleop-" + options.world;
  if (planner_address.empty() != sim_address.empty()) return flags.UsageError("give both --planner and --sim, or neither");
  if (!(budget_sim_s >= 0.0 && budget_sim_s <= 1e7)) return flags.UsageError("--budget-sim-s must be in [0, 1e7]");
  if (!(speedup >= 0.1 && speedup <= 100.0)) return flags.UsageError("--speedup must be in [0.1, 100]");
  std::vector<ScriptStep> script;
  std::string script_error;
  if (!script_text.empty() && !ParseScript(script_text, &script, &script_error)) return flags.UsageError("--script: " + script_error);
  if (script.empty() && !isatty(STDIN_FILENO)) return flags.UsageError("the keyboard needs a terminal on stdin (or give --script)");
  std::string security_error;
  if (!setup.security.Load(&security_error)) return flags.UsageError(security_error);
  for (const std::string& address : {planner_address, sim_address}) {
    if (!address.empty() && !setup.security.SafeFor(address, &security_error)) return flags.UsageError(security_error);
  }

  const bool live = isatty(STDERR_FILENO);
  EpisodeServers servers;
  std::string error;
  setup.planner_address = planner_address;
  setup.sim_address = sim_address;
  setup.worlds_dir = worlds_dir;
  setup.oracle_cache = oracle_cache;
  setup.out = out;
  setup.no_oracle = no_oracle;
  setup.check_strategy = false;   // a human drives: the planner only keeps the map
  if (!PrepareEpisode(setup, live, &options, &servers, &error)) {
    std::cerr << "save teleop: " << error << "\n";
    return 1;
  }

  EpisodeResult result;
  EpisodeRunner runner(servers.planner(), servers.sim(), options, &result, &error);
  std::unique_ptr<RawTerminal> terminal;
  if (script.empty()) terminal = std::make_unique<RawTerminal>();
  DriveCommand command;
  std::string last_event;
  TimelineRow last_row;
  const auto show = [&](const TimelineRow& r) {
    last_row = r;
    if (!live) return;
    std::cerr << "\r\033[K" << std::fixed << std::setprecision(1) << "sim " << r.sim_time_s << " s  v "
              << std::setprecision(2) << command.linear() << " m/s  w " << command.angular() << " rad/s  objects "
              << r.objects_detected << "/" << result.objects_total << "  ORI " << std::setprecision(3) << r.ori;
    if (r.ori_achievable >= 0) std::cerr << " (of achievable " << r.ori_achievable << ")";
    std::cerr << "  " << last_event << "  [wasd/arrows, space, +/-, q]" << std::flush;
  };
  bool ok = runner.Start() && runner.Measure(show);
  if (ok && live && script.empty()) {
    std::cerr << "\ndrive with w a s d or the arrows, space stops, + and - change the speed, q quits\n";
  }
  KeySource keys(terminal.get(), script);
  DriveEnd end;
  if (ok) {
    ok = DriveLoop(runner, keys, terminal != nullptr, budget_sim_s, speedup, command, last_event, last_row.sim_time_s, show,
                   last_row, &end);
  }
  const std::string end_reason = end.reason, end_detail = end.detail;
  terminal.reset();
  if (live) std::cerr << "\n";
  if (ok) ok = runner.Capture() && runner.Measure(nullptr) && runner.Finish();
  if (ok && !end_reason.empty()) {   // a failure keeps its ERROR
    result.end_reason = end_reason;
    result.end_detail = end_detail;
  }
  std::string write_error;
  const bool written = !result.timeline.empty() && WriteEpisodeFiles(result, out, &write_error);
  if (!ok) {
    std::cerr << "save teleop: " << error << "\n";
    if (written) std::cerr << "the drive so far is in " << out << "\n";
    return 1;
  }
  if (!written) {
    std::cerr << "save teleop: " << write_error << "\n";
    return 1;
  }
  const TimelineRow& last = result.timeline.back();
  std::cout << std::fixed << std::setprecision(3) << "world " << result.world << ", human: ORI " << last.ori << ", ONI "
            << last.oni << " (" << last.objects_detected << " of " << result.objects_total << " objects), "
            << std::setprecision(1) << last.path_length_m << " m, sim " << last.sim_time_s << " s; ended "
            << result.end_reason << "\nfiles: " << out << "/{timeline.csv,summary.json,objects.csv,decisions.csv,map.ot,map/}\n";
  return 0;
}

}  // namespace save::client
