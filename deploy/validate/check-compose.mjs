// Checks deploy/compose.yaml for what docs/deploy.md says it holds: the three services,
// the servers' health checks, secrets, read-only roots and TLS/token flags, the planner's
// data volume, and the one-shot exploration waiting for both to be healthy.
// Usage: node check-compose.mjs deploy/compose.yaml
import { readFileSync } from "node:fs";
import { parse } from "yaml";
import assert from "node:assert/strict";

const compose = parse(readFileSync(process.argv[2], "utf8"));
const s = compose.services;
assert.deepEqual(Object.keys(s).sort(), ["explore", "planner", "sim"]);
for (const name of ["planner", "sim"]) {
  assert.deepEqual(s[name].healthcheck.test.slice(0, 3), ["CMD", "save", "health"], name);
  for (const secret of ["server.pem", "server.key", "tokens.yaml"]) assert.ok(s[name].secrets.includes(secret), name + " " + secret);
  assert.equal(s[name].read_only, true, name);
  for (const flag of ["--tls-cert=", "--tls-key=", "--tokens="]) {
    assert.ok(s[name].command.some((a) => a.startsWith(flag)), `${name} ${flag}`);
  }
}
assert.ok(s.planner.volumes.includes("planner-data:/var/lib/save"));
assert.ok(s.planner.command.includes("--data-dir=/var/lib/save/sessions"));
assert.deepEqual(s.explore.depends_on, { planner: { condition: "service_healthy" }, sim: { condition: "service_healthy" } });
assert.ok(s.explore.volumes.includes("results:/results"));
assert.equal(s.explore.restart, "no");
assert.ok(s.explore.command.some((a) => a.startsWith("--token-file=")) && s.explore.command.some((a) => a.startsWith("--tls-ca=")));
assert.deepEqual(Object.keys(compose.secrets).sort(), ["ca.pem", "robot-1.token", "server.key", "server.pem", "tokens.yaml"]);
assert.deepEqual(Object.keys(compose.volumes).sort(), ["planner-data", "results"]);
console.log("compose.yaml: 3 services, their health checks, secrets and volumes as documented");
