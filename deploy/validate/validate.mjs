// Validates Kubernetes manifests offline, in two passes (scripts/test-deploy):
//  1. every document against the JSON schema of its apiVersion/kind (kubernetes-models):
//     types, enums, required fields, unknown kinds;
//  2. TypeScript's excess-property check over every document typed as its kind's
//     interface: a misspelled field (`imagePullPolice`) fails, which pass 1 lets through.
// Usage: node validate.mjs FILE.yaml...   Exit code 0 when every document passes.
import { mkdirSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { execFileSync } from "node:child_process";
import { fileURLToPath } from "node:url";
import { parseAllDocuments } from "yaml";

const here = dirname(fileURLToPath(import.meta.url));
let failures = 0;
const typed = [];   // [id, apiVersion, kind, object] for pass 2

for (const file of process.argv.slice(2)) {
  const documents = parseAllDocuments(readFileSync(file, "utf8"));
  for (const [i, doc] of documents.entries()) {
    const where = `${file}#${i}`;
    if (doc.errors.length) {
      failures++;
      console.log(`FAIL ${where}: YAML: ${doc.errors[0].message}`);
      continue;
    }
    const object = doc.toJS();
    if (object == null) continue;   // an empty document
    const id = `${where} ${object.apiVersion}/${object.kind} ${object.metadata?.name ?? "?"}`;
    let Kind;
    try {
      Kind = (await import(`kubernetes-models/${object.apiVersion}`))[object.kind];
    } catch {
      Kind = undefined;
    }
    if (typeof Kind !== "function") {
      failures++;
      console.log(`FAIL ${id}: unknown apiVersion/kind`);
      continue;
    }
    try {
      new Kind(object).validate();
      typed.push([id, object.apiVersion, object.kind, object]);
    } catch (e) {
      failures++;
      console.log(`FAIL ${id}`);
      for (const x of e.errors ?? [e]) console.log(`     ${x.instancePath || "/"} ${x.message}`);
    }
  }
}

// Pass 2: one typed constant per document; tsc reports any field its kind does not have.
if (typed.length) {
  const dir = join(here, ".check");
  rmSync(dir, { recursive: true, force: true });
  mkdirSync(dir);
  const lines = typed.map(([id, apiVersion, kind, object], n) =>
    `import type { I${kind} as T${n} } from "kubernetes-models/${apiVersion}/${kind}";\n` +
    `// ${id}\nexport const d${n}: T${n} = ${JSON.stringify(object)};\n`);
  writeFileSync(join(dir, "manifests.ts"), lines.join("\n"));
  writeFileSync(join(dir, "tsconfig.json"), JSON.stringify({
    compilerOptions: { strict: true, noEmit: true, skipLibCheck: true, module: "esnext", moduleResolution: "bundler",
                       target: "es2022", types: [] },
    files: ["manifests.ts"],
  }));
  try {
    execFileSync(join(here, "node_modules", ".bin", "tsc"), ["-p", dir], { encoding: "utf8", stdio: "pipe" });
  } catch (e) {
    const out = `${e.stdout ?? ""}${e.stderr ?? ""}`;
    const source = readFileSync(join(dir, "manifests.ts"), "utf8").split("\n");
    for (const line of out.split("\n").filter((l) => l.includes("error TS"))) {
      const m = line.match(/manifests\.ts\((\d+),/);
      const id = m ? source[Number(m[1]) - 2]?.replace(/^\/\/ /, "") : "";
      failures++;
      console.log(`FAIL ${id}: ${line.replace(/^.*error /, "")}`);
    }
    if (!out.includes("error TS")) {
      failures++;
      console.log(`FAIL tsc: ${out.trim()}`);
    }
  }
  rmSync(dir, { recursive: true, force: true });
}
for (const [id] of typed) if (!failures) console.log(`ok   ${id}`);
console.log(failures ? `${failures} problem(s)` : `${typed.length} document(s) valid`);
process.exit(failures ? 1 : 0);
