#!/usr/bin/env node
// Offline checks of Kubernetes manifests (deploy/k8s), three layers deep:
//
//  1. schema: every object against its kubernetes-models class (types, required fields,
//     e.g. a gRPC probe without a port);
//  2. unknown fields: kubernetes-models accepts any extra key (a typo such as
//     `readinesProbe` would pass), so every key is also looked up in the models' TypeScript
//     declarations, which list each type's fields;
//  3. references between objects: selectors match pod labels, probes and Services name
//     declared ports, configMapKeyRefs and $(VAR)s resolve, volumes exist, the HPA targets a
//     Deployment with CPU requests, and the grace period covers preStop + the server's drain.
//     With --server-binary, every --flag in a motiongraph-server container's args must be one
//     the binary's --help lists.
//  4. sharded graph builds (deploy/k8s/build-job): a container running `motiongraph build
//     --shard=I/N` must be in an Indexed Job, take I from the completion-index annotation and N
//     equal to the Job's completions; a `motiongraph merge` must read a directory that such a
//     Job writes its parts to, on the same volume, and write its graph to a writable mount.
//     With --cli-binary, every --flag must be one `motiongraph <verb> --help` lists.
//
// Inputs are directories with a kustomization.yaml (resources, namespace, images and inline
// JSON6902 patches are applied, as `kubectl apply -k` would; anything else is an error, never
// silently ignored) or plain manifest files.
//
//   node validate_k8s.js [--modules DIR] [--server-binary PATH] [--cli-binary PATH] INPUT...
//   node validate_k8s.js [--modules DIR] --expect-errors FILE...
//       each FILE must fail, with an error containing its "# expect: TEXT" line(s)
//
// --modules: the node_modules directory holding kubernetes-models and js-yaml.
// Exit: 0 all good, 1 problems found (listed), 2 usage or setup error.
"use strict";

const fs = require("fs");
const path = require("path");
const childProcess = require("child_process");

// ------------------------------------------------------------------------------ arguments
const argv = process.argv.slice(2);
let modules = path.join(process.cwd(), "node_modules");
let serverBinary = "";
let cliBinary = "";
let expectErrors = false;
const inputs = [];
for (let i = 0; i < argv.length; ++i) {
  if (argv[i] === "--modules") modules = argv[++i];
  else if (argv[i] === "--server-binary") serverBinary = argv[++i];
  else if (argv[i] === "--cli-binary") cliBinary = argv[++i];
  else if (argv[i] === "--expect-errors") expectErrors = true;
  else if (argv[i].startsWith("--")) usage(`unknown option ${argv[i]}`);
  else inputs.push(argv[i]);
}
if (inputs.length === 0) usage("no input");

function usage(why) {
  console.error(`validate_k8s: ${why}\n` +
    "usage: validate_k8s.js [--modules DIR] [--server-binary PATH] [--cli-binary PATH] INPUT...\n" +
    "       validate_k8s.js [--modules DIR] --expect-errors FILE...");
  process.exit(2);
}

function requireModule(name) {
  try {
    return require(require.resolve(name, { paths: [modules] }));
  } catch (e) {
    console.error(`validate_k8s: cannot load ${name} from ${modules} (${e.message}); ` +
      "install it with npm (tests/deploy/npm/package.json)");
    process.exit(2);
  }
}
const yaml = requireModule("js-yaml");
const modelsRoot = path.dirname(require.resolve("kubernetes-models/package.json",
  { paths: [modules] }));

// ------------------------------------------------------------------------------- loading
// An object plus where it came from, for messages.
function loadFile(file) {
  const docs = yaml.loadAll(fs.readFileSync(file, "utf8"), null, { filename: file });
  return docs.filter((d) => d !== null && d !== undefined)
    .map((obj, i) => ({ obj, where: `${file}#${i + 1}` }));
}

const KUSTOMIZE_KEYS = new Set(["apiVersion", "kind", "resources", "namespace", "images",
  "patches"]);

// kustomize refuses a directory resource that contains a kustomization already being loaded
// (an overlay inside its own base: "cycle detected: candidate root ... contains visited root").
function checkNoCycle(file, candidate, visiting) {
  for (const v of visiting) {
    const rel = path.relative(candidate, v);
    if (!rel.startsWith("..") && !path.isAbsolute(rel)) {
      throw new Error(`${file}: cycle: resource ${candidate} contains ${v}, which is being loaded ` +
        "(kustomize refuses it: keep the base in a sibling directory)");
    }
  }
}

function loadKustomization(dir, visiting = []) {
  const file = ["kustomization.yaml", "kustomization.yml"].map((f) => path.join(dir, f))
    .find((f) => fs.existsSync(f));
  if (!file) throw new Error(`${dir}: no kustomization.yaml`);
  const k = yaml.load(fs.readFileSync(file, "utf8"), { filename: file });
  for (const key of Object.keys(k)) {
    if (!KUSTOMIZE_KEYS.has(key)) throw new Error(`${file}: kustomization key '${key}' is not supported here`);
  }
  let items = [];
  for (const r of k.resources || []) {
    const p = path.resolve(dir, r);
    if (fs.statSync(p).isDirectory()) {
      checkNoCycle(file, p, [...visiting, path.resolve(dir)]);
      items = items.concat(loadKustomization(p, [...visiting, path.resolve(dir)]));
    } else {
      items = items.concat(loadFile(p));
    }
  }
  for (const patch of k.patches || []) {
    if (typeof patch.patch !== "string" || !patch.target) {
      throw new Error(`${file}: only inline JSON6902 patches with a target are supported`);
    }
    const t = patch.target;
    const hits = items.filter(({ obj }) => obj.kind === t.kind &&
      (!t.name || (obj.metadata && obj.metadata.name === t.name)) &&
      (!t.group || obj.apiVersion.split("/")[0] === t.group) &&
      (!t.version || obj.apiVersion.split("/").pop() === t.version));
    if (hits.length === 0) throw new Error(`${file}: patch target ${JSON.stringify(t)} matches nothing`);
    const ops = yaml.load(patch.patch);
    for (const hit of hits) {
      for (const op of ops) applyJsonPatch(hit.obj, op, file);
      hit.where += ` (patched by ${file})`;
    }
  }
  for (const { obj } of items) {
    if (k.namespace && obj.kind !== "Namespace") {
      obj.metadata = obj.metadata || {};
      obj.metadata.namespace = k.namespace;
    }
    for (const image of k.images || []) {
      for (const c of podContainers(obj)) {
        const [name, tag] = splitImage(c.image);
        if (name === image.name) {
          c.image = `${image.newName || name}:${image.newTag || tag}`;
        }
      }
    }
  }
  return items;
}

function splitImage(ref) {
  const at = ref.lastIndexOf(":");
  return at > ref.lastIndexOf("/") ? [ref.slice(0, at), ref.slice(at + 1)] : [ref, "latest"];
}

// RFC 6902 add/replace/remove/test, enough for kustomize's inline patches.
function applyJsonPatch(doc, op, file) {
  const parts = op.path.split("/").slice(1).map((p) => p.replace(/~1/g, "/").replace(/~0/g, "~"));
  const last = parts.pop();
  let parent = doc;
  for (const p of parts) {
    parent = parent[Array.isArray(parent) ? Number(p) : p];
    if (parent === undefined) throw new Error(`${file}: patch path ${op.path} does not exist`);
  }
  const index = Array.isArray(parent) ? (last === "-" ? parent.length : Number(last)) : last;
  if (Array.isArray(parent) && !(index >= 0 && index <= parent.length)) {
    throw new Error(`${file}: patch path ${op.path}: bad index`);
  }
  switch (op.op) {
    case "add":
      if (Array.isArray(parent)) parent.splice(index, 0, op.value);
      else parent[index] = op.value;
      break;
    case "replace":
    case "remove":
    case "test":
      if (parent[index] === undefined) throw new Error(`${file}: patch path ${op.path} does not exist`);
      if (op.op === "replace") parent[index] = op.value;
      if (op.op === "remove") Array.isArray(parent) ? parent.splice(index, 1) : delete parent[index];
      if (op.op === "test" && JSON.stringify(parent[index]) !== JSON.stringify(op.value)) {
        throw new Error(`${file}: patch test ${op.path} failed`);
      }
      break;
    default:
      throw new Error(`${file}: patch op '${op.op}' is not supported`);
  }
}

function loadInput(p) {
  if (fs.statSync(p).isDirectory()) return loadKustomization(p);
  return loadFile(p);
}

// ------------------------------------------------------------------------------ 1. schema
function modelFile(obj) {
  if (typeof obj.apiVersion !== "string" || typeof obj.kind !== "string") return null;
  const [group, version] = obj.apiVersion.includes("/") ? obj.apiVersion.split("/")
    : [null, obj.apiVersion];
  return path.join(modelsRoot, group ? `${group}/${version}` : version, obj.kind);
}

function checkSchema({ obj, where }, errors) {
  const file = modelFile(obj);
  if (!file || !fs.existsSync(`${file}.js`)) {
    errors.push(`${where}: unknown apiVersion/kind ${obj.apiVersion} ${obj.kind}`);
    return false;
  }
  const Model = require(`${file}.js`)[obj.kind];
  try {
    new Model(obj).validate();
  } catch (e) {
    errors.push(`${where}: ${obj.kind} ${name(obj)}: schema: ${e.message}`);
  }
  return true;
}

// ---------------------------------------------------------------------- 2. unknown fields
// Parses "export interface IX { "field"?: Type; ... }" from a model's .d.ts file.
const interfaceCache = new Map();
function readInterface(dtsFile) {
  if (interfaceCache.has(dtsFile)) return interfaceCache.get(dtsFile);
  const text = fs.readFileSync(dtsFile, "utf8");
  const imports = new Map();
  for (const m of text.matchAll(/^import \{ ([^}]+) \} from "([^"]+)";$/gm)) {
    for (const ident of m[1].split(",").map((s) => s.trim())) imports.set(ident, m[2]);
  }
  let fields = null;  // null: a type alias (number | string ...), a leaf.
  const start = text.search(/^export interface I\w+( extends [\w, ]+)? \{$/m);
  if (start >= 0) {
    fields = new Map();
    const body = text.slice(start, text.indexOf("\n}", start));
    for (const m of body.matchAll(/^ {4}"([^"]+)"\??: (.+)$/gm)) {
      fields.set(m[1], m[2].replace(/;$/, ""));
    }
  }
  const result = { fields, imports, dir: path.dirname(dtsFile) };
  interfaceCache.set(dtsFile, result);
  return result;
}

function resolveType(iface, typeText) {
  const array = /^Array<(\w+)>$/.exec(typeText);
  const ident = array ? array[1] : typeText;
  const from = iface.imports.get(ident);
  if (!from) return null;  // string, number, a literal, an inline map: nothing to walk.
  const file = from.startsWith(".") ? path.join(iface.dir, `${from}.d.ts`)
    : path.join(path.dirname(require.resolve(`${from.split("/").slice(0, 2).join("/")}/package.json`,
      { paths: [modules] })), `${from.split("/").slice(2).join("/")}.d.ts`);
  return { file, array: Boolean(array) };
}

function checkFields(value, dtsFile, at, errors) {
  if (value === null || typeof value !== "object") return;
  const iface = readInterface(dtsFile);
  if (!iface.fields) return;
  for (const [key, child] of Object.entries(value)) {
    const type = iface.fields.get(key);
    if (type === undefined) {
      errors.push(`${at}.${key}: unknown field`);
      continue;
    }
    const next = resolveType(iface, type);
    if (!next) continue;
    if (next.array && Array.isArray(child)) {
      child.forEach((c, i) => checkFields(c, next.file, `${at}.${key}[${i}]`, errors));
    } else if (!next.array) {
      checkFields(child, next.file, `${at}.${key}`, errors);
    }
  }
}

// ------------------------------------------------------------------------ 3. references
function name(obj) {
  return (obj.metadata && obj.metadata.name) || "(unnamed)";
}
function ns(obj) {
  return (obj.metadata && obj.metadata.namespace) || "default";
}
function podSpec(obj) {
  if (!obj.spec) return null;
  if (obj.kind === "Pod") return obj.spec;
  return (obj.spec.template && obj.spec.template.spec) || null;
}
function podContainers(obj) {
  const spec = podSpec(obj);
  return spec ? [...(spec.initContainers || []), ...(spec.containers || [])] : [];
}
function matches(selector, labels) {
  return Object.entries(selector || {}).every(([k, v]) => (labels || {})[k] === v);
}
const WORKLOADS = new Set(["Deployment", "StatefulSet", "DaemonSet", "ReplicaSet", "Job"]);

function checkReferences(items, errors) {
  const objs = items.map((i) => i.obj);
  const find = (kind, namespace, n) => objs.find((o) => o.kind === kind && ns(o) === namespace &&
    name(o) === n);
  const namespaces = objs.filter((o) => o.kind === "Namespace").map(name);

  for (const { obj, where } of items) {
    const at = `${where}: ${obj.kind} ${name(obj)}`;
    if (obj.kind !== "Namespace" && namespaces.length > 0 && !namespaces.includes(ns(obj))) {
      errors.push(`${at}: namespace '${ns(obj)}' is not among the Namespaces defined (${namespaces})`);
    }
    if (WORKLOADS.has(obj.kind) && obj.spec && obj.spec.selector) {
      const labels = obj.spec.template && obj.spec.template.metadata &&
        obj.spec.template.metadata.labels;
      if (!matches(obj.spec.selector.matchLabels, labels)) {
        errors.push(`${at}: spec.selector.matchLabels do not match the pod template's labels`);
      }
    }
    const spec = podSpec(obj);
    if (spec) checkPod(obj, spec, at, find, errors);

    if (obj.kind === "Service" && obj.spec && obj.spec.selector) {
      const pods = objs.filter((o) => WORKLOADS.has(o.kind) && ns(o) === ns(obj) &&
        matches(obj.spec.selector, o.spec.template.metadata.labels));
      if (pods.length === 0) errors.push(`${at}: selector matches no workload's pods`);
      for (const port of obj.spec.ports || []) {
        if (typeof port.targetPort !== "string") continue;
        const named = pods.some((p) => podContainers(p).some((c) =>
          (c.ports || []).some((cp) => cp.name === port.targetPort)));
        if (!named) errors.push(`${at}: targetPort '${port.targetPort}' is no container port name`);
      }
    }
    if (obj.kind === "HorizontalPodAutoscaler" && obj.spec) {
      const ref = obj.spec.scaleTargetRef || {};
      const target = find(ref.kind, ns(obj), ref.name);
      if (!target) {
        errors.push(`${at}: scaleTargetRef ${ref.kind} ${ref.name} is not defined`);
      } else if ((obj.spec.metrics || []).some((m) => m.resource && m.resource.name === "cpu" &&
        m.resource.target && m.resource.target.type === "Utilization")) {
        const missing = podContainers(target).filter((c) =>
          !(c.resources && c.resources.requests && c.resources.requests.cpu));
        if (missing.length) errors.push(`${at}: CPU utilization needs requests.cpu on ${missing.map((c) => c.name)}`);
      }
      if (obj.spec.minReplicas > obj.spec.maxReplicas) errors.push(`${at}: minReplicas > maxReplicas`);
    }
    if (obj.kind === "PodDisruptionBudget" && obj.spec && obj.spec.selector) {
      const any = objs.some((o) => WORKLOADS.has(o.kind) && ns(o) === ns(obj) &&
        matches(obj.spec.selector.matchLabels, o.spec.template.metadata.labels));
      if (!any) errors.push(`${at}: selector matches no workload's pods`);
    }
  }
}

function checkPod(obj, spec, at, find, errors) {
  const volumes = new Set((spec.volumes || []).map((v) => v.name));
  for (const v of spec.volumes || []) {
    if (v.configMap && !find("ConfigMap", ns(obj), v.configMap.name) && !v.configMap.optional) {
      errors.push(`${at}: volume ${v.name}: ConfigMap ${v.configMap.name} is not defined`);
    }
    if (v.persistentVolumeClaim && !find("PersistentVolumeClaim", ns(obj), v.persistentVolumeClaim.claimName)) {
      errors.push(`${at}: volume ${v.name}: PersistentVolumeClaim ${v.persistentVolumeClaim.claimName} is not defined`);
    }
  }
  for (const c of podContainers(obj)) {
    const cat = `${at}: container ${c.name}`;
    const ports = c.ports || [];
    for (const kind of ["startupProbe", "readinessProbe", "livenessProbe"]) {
      const probe = c[kind];
      if (!probe) continue;
      const action = probe.grpc || probe.tcpSocket || probe.httpGet;
      if (action && !ports.some((p) => p.containerPort === action.port || p.name === action.port)) {
        errors.push(`${cat}: ${kind} port ${action.port} is not a declared container port`);
      }
      if ((kind === "livenessProbe" || kind === "startupProbe") && probe.successThreshold > 1) {
        errors.push(`${cat}: ${kind}.successThreshold must be 1`);
      }
    }
    for (const m of c.volumeMounts || []) {
      if (!volumes.has(m.name)) errors.push(`${cat}: volumeMount ${m.name} names no volume`);
    }
    // Environment as the kubelet would set it, for $(VAR) in args.
    const env = new Map();
    for (const e of c.env || []) {
      const ref = e.valueFrom && e.valueFrom.configMapKeyRef;
      if (ref) {
        const cm = find("ConfigMap", ns(obj), ref.name);
        if (!cm && !ref.optional) {
          errors.push(`${cat}: env ${e.name}: ConfigMap ${ref.name} is not defined`);
        } else if (cm && !(cm.data && ref.key in cm.data) && !ref.optional) {
          errors.push(`${cat}: env ${e.name}: ConfigMap ${ref.name} has no key '${ref.key}'`);
        }
        env.set(e.name, cm && cm.data ? cm.data[ref.key] : undefined);
      } else if (e.valueFrom && e.valueFrom.fieldRef) {
        const fieldPath = e.valueFrom.fieldRef.fieldPath || "";
        if (!FIELD_PATHS.some((re) => re.test(fieldPath))) {
          errors.push(`${cat}: env ${e.name}: fieldRef ${fieldPath} is not a field the downward API offers`);
        }
        if (fieldPath.includes(COMPLETION_INDEX) && !(obj.kind === "Job" && obj.spec.completionMode === "Indexed")) {
          errors.push(`${cat}: env ${e.name}: the completion index exists only in an Indexed Job`);
        }
        // A placeholder without slashes, so flags built from it still split.
        env.set(e.name, fieldPath.includes(COMPLETION_INDEX) ? INDEX_VALUE : "<fieldRef>");
      } else {
        env.set(e.name, e.value);
      }
    }
    const args = (c.args || []).map((a) => String(a).replace(/\$\((\w+)\)/g, (whole, v) => {
      if (!env.has(v)) errors.push(`${cat}: args use $(${v}), which is not in env`);
      return env.has(v) ? env.get(v) : whole;
    }));
    const cli = (c.command || []).length > 0 && /(^|\/)motiongraph$/.test(c.command[0]);
    if (cli) {
      checkCliArgs(obj, args, cat, errors);
    } else if (/motiongraph-server/.test(c.image || "")) {
      checkServerArgs(spec, c, args, cat, errors);
    }
  }
}

// Fields a container's env may take from the downward API (fieldRef).
const FIELD_PATHS = [/^metadata\.(name|namespace|uid)$/, /^metadata\.(labels|annotations)\['[^']+'\]$/,
  /^spec\.(nodeName|serviceAccountName)$/, /^status\.(hostIP|hostIPs|podIP|podIPs)$/];
const COMPLETION_INDEX = "batch.kubernetes.io/job-completion-index";
const INDEX_VALUE = "<completion-index>";

// `motiongraph VERB args`: flags the verb knows (with --cli-binary); shards and merges are
// collected for the cross-checks of checkShardedBuilds.
const cliFlags = new Map();
const shardWriters = [];
const mergeReaders = [];
function flagValue(args, flag) {
  const hit = args.find((a) => a.startsWith(`${flag}=`));
  return hit === undefined ? undefined : hit.slice(flag.length + 1);
}
function checkCliArgs(obj, args, cat, errors) {
  const verb = args[0];
  if (cliBinary && verb) {
    if (!cliFlags.has(verb)) {
      let help = "";
      try {
        help = childProcess.execFileSync(cliBinary, [verb, "--help"], { encoding: "utf8" });
      } catch (e) {
        errors.push(`${cat}: '${verb}' is not a motiongraph verb (${cliBinary} ${verb} --help failed)`);
      }
      cliFlags.set(verb, new Set([...help.matchAll(/(--[a-z0-9-]+)/g)].map((m) => m[1])));
    }
    for (const a of args.slice(1)) {
      const flag = a.split("=")[0];
      if (flag.startsWith("--") && !cliFlags.get(verb).has(flag)) {
        errors.push(`${cat}: ${flag} is not a \`motiongraph ${verb}\` flag (${cliBinary} ${verb} --help)`);
      }
    }
  }
  const mounts = podContainers(obj).flatMap((c) => c.volumeMounts || []);
  const volumes = (podSpec(obj).volumes || []);
  const claimAt = (file) => {
    const m = mounts.filter((v) => file.startsWith(`${v.mountPath.replace(/\/$/, "")}/`))
      .sort((x, y) => y.mountPath.length - x.mountPath.length)[0];
    const vol = m && volumes.find((v) => v.name === m.name);
    return m ? { mount: m, claim: vol && vol.persistentVolumeClaim && vol.persistentVolumeClaim.claimName } : null;
  };
  const out = flagValue(args, "--out");
  if (out !== undefined) {
    const at = claimAt(out);
    if (!at) errors.push(`${cat}: --out ${out} is on no mounted volume (lost with the pod)`);
    else if (at.mount.readOnly) errors.push(`${cat}: --out ${out} is on read-only mount ${at.mount.name}`);
  }
  if (verb === "build" && flagValue(args, "--shard") !== undefined) {
    const [index, count] = flagValue(args, "--shard").split("/");
    if (!(obj.kind === "Job" && obj.spec.completionMode === "Indexed")) {
      errors.push(`${cat}: build --shard runs in an Indexed Job (one pod per shard)`);
      return;
    }
    if (index !== INDEX_VALUE) {
      errors.push(`${cat}: --shard index '${index}' must come from the completion index (fieldRef metadata.annotations['${COMPLETION_INDEX}'])`);
    }
    if (Number(count) !== obj.spec.completions) {
      errors.push(`${cat}: --shard count ${count} is not the Job's completions ${obj.spec.completions}`);
    }
    if (obj.spec.parallelism !== undefined && obj.spec.parallelism > obj.spec.completions) {
      errors.push(`${cat}: parallelism ${obj.spec.parallelism} exceeds completions ${obj.spec.completions}`);
    }
    if (out !== undefined) shardWriters.push({ cat, dir: path.posix.dirname(out), at: claimAt(out) });
  }
  if (verb === "merge") {
    for (const dir of args.slice(1).filter((a) => !a.startsWith("--"))) {
      mergeReaders.push({ cat, dir: dir.replace(/\/$/, ""), at: claimAt(`${dir}/x`) });
    }
  }
}

function checkShardedBuilds(errors) {
  for (const m of mergeReaders) {
    const writer = shardWriters.find((w) => w.dir === m.dir);
    if (!writer) {
      errors.push(`${m.cat}: merge reads ${m.dir}, where no Indexed Job writes parts ` +
        `(they go to ${shardWriters.map((w) => w.dir).join(", ") || "nowhere"})`);
    } else if (!m.at || !writer.at || m.at.claim !== writer.at.claim ||
      m.at.mount.mountPath !== writer.at.mount.mountPath) {
      errors.push(`${m.cat}: merge reads ${m.dir} from another volume than the shards write it to`);
    }
  }
  shardWriters.length = 0;
  mergeReaders.length = 0;
}

// The motiongraph-server container: flags exist, and the pod waits for the drain.
let serverFlags = null;
function checkServerArgs(spec, c, args, cat, errors) {
  if (serverBinary) {
    if (!serverFlags) {
      const help = childProcess.execFileSync(serverBinary, ["--help"], { encoding: "utf8" });
      serverFlags = new Set([...help.matchAll(/(--[a-z0-9-]+)/g)].map((m) => m[1]));
    }
    for (const a of args) {
      const flag = a.split("=")[0];
      if (flag.startsWith("--") && !serverFlags.has(flag)) {
        errors.push(`${cat}: ${flag} is not a motiongraph-server flag (${serverBinary} --help)`);
      }
    }
  }
  const drain = args.map((a) => /^--drain-timeout-s=(.+)$/.exec(a)).find(Boolean);
  const drainS = drain ? Number(drain[1]) : 20;  // The server's default.
  const pre = c.lifecycle && c.lifecycle.preStop;
  const sleepS = pre && pre.exec && pre.exec.command && /sleep$/.test(pre.exec.command[0])
    ? Number(pre.exec.command[1]) : pre && pre.sleep ? pre.sleep.seconds : 0;
  const grace = spec.terminationGracePeriodSeconds === undefined ? 30
    : spec.terminationGracePeriodSeconds;
  if (!(grace > drainS + sleepS)) {
    errors.push(`${cat}: terminationGracePeriodSeconds ${grace} must exceed preStop ` +
      `${sleepS} s + --drain-timeout-s ${drainS} s, or the drain is cut by SIGKILL`);
  }
}

// ----------------------------------------------------------------------------------- main
function validate(input) {
  const errors = [];
  let items;
  try {
    items = loadInput(input);
  } catch (e) {
    return { errors: [e.message], count: 0 };
  }
  for (const item of items) {
    if (checkSchema(item, errors)) {
      checkFields(item.obj, `${modelFile(item.obj)}.d.ts`, `${item.where}: ${item.obj.kind}`, errors);
    }
  }
  checkReferences(items, errors);
  checkShardedBuilds(errors);
  return { errors, count: items.length };
}

let failed = false;
for (const input of inputs) {
  const { errors, count } = validate(input);
  if (expectErrors) {
    const wanted = [...fs.readFileSync(input, "utf8").matchAll(/^# expect: (.+)$/gm)].map((m) => m[1]);
    if (wanted.length === 0) {
      console.log(`FAIL ${input}: no "# expect:" line`);
      failed = true;
    }
    for (const w of wanted) {
      const ok = errors.some((e) => e.includes(w));
      console.log(`${ok ? "ok  " : "FAIL"} ${input}: expects "${w}"`);
      if (!ok) {
        failed = true;
        for (const e of errors) console.log(`       got: ${e}`);
      }
    }
  } else {
    for (const e of errors) console.log(`error: ${e}`);
    console.log(`${errors.length ? "FAIL" : "ok  "} ${input}: ${count} object(s), ${errors.length} problem(s)`);
    failed = failed || errors.length > 0;
  }
}
process.exit(failed ? 1 : 0);
