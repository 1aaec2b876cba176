// The page in headless Chromium, on both of its paths: WebGPU (--enable-unsafe-webgpu, a
// SwiftShader adapter on a machine without a GPU) and WebGL2 (without the flag).
//
//   node web/tests/browser.mjs [--bench]
//
// Serves target/site (or $SITE_DIR) on 127.0.0.1, drives /usr/bin/chromium (or $CHROMIUM)
// through playwright-core, and compares the canvas with `vortex-apf render` (the binary at
// $VORTEX_APF, else $CARGO_TARGET_DIR/release/vortex-apf). Failed comparisons leave their images
// in $OUT_DIR (default target/web-tests). With --bench it prints the README's figures instead.
// Exits non-zero when any check fails, or when there is no browser to run them in.

import { execFileSync } from "node:child_process";
import { existsSync, mkdirSync, readFileSync, rmSync } from "node:fs";
import { createServer } from "node:http";
import { extname, join, normalize, resolve } from "node:path";
import { chromium } from "playwright-core";

const root = resolve(new URL("../..", import.meta.url).pathname);
const site = resolve(root, process.env.SITE_DIR ?? "target/site");
const browserPath = process.env.CHROMIUM ?? "/usr/bin/chromium";
const targetDir = resolve(root, process.env.CARGO_TARGET_DIR ?? "target");
const cli = process.env.VORTEX_APF ?? join(targetDir, "release", "vortex-apf");
const outDir = resolve(root, process.env.OUT_DIR ?? "target/web-tests");
const bench = process.argv.includes("--bench");

/// A page can take a while on SwiftShader with two busy cores.
const READY_MS = 90_000;
/// Mean FLIP error allowed between the canvas and `vortex-apf render` (compare's default).
const FLIP_THRESHOLD = "0.01";

function fail(message) {
  console.error(`browser tests: ${message}`);
  process.exit(1);
}

if (!existsSync(browserPath)) {
  fail(`no Chromium at ${browserPath} (apt-get install -y chromium, or set CHROMIUM)`);
}
if (!existsSync(join(site, "index.html"))) {
  fail(`no site at ${site}; build it first with bash web/build.sh`);
}

const types = { ".html": "text/html", ".js": "text/javascript", ".wasm": "application/wasm" };

function serve() {
  const server = createServer((request, response) => {
    const path = normalize(decodeURIComponent(new URL(request.url, "http://x").pathname));
    const file = join(site, path === "/" ? "index.html" : path);
    if (!file.startsWith(site) || !existsSync(file)) {
      response.writeHead(404).end();
      return;
    }
    response.writeHead(200, { "content-type": types[extname(file)] ?? "application/octet-stream" });
    response.end(readFileSync(file));
  });
  return new Promise((ok) => server.listen(0, "127.0.0.1", () => ok(server)));
}

/// Each launch starts from a fresh temporary profile (playwright's own user-data-dir).
async function launch(webgpu) {
  const args = [
    "--no-sandbox",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
  ];
  // Without a GPU, WebGPU runs on SwiftShader; --disable-gpu would turn that off too. Chromium
  // headless presents a WebGPU canvas only once on its default GL compositor (the next frame's
  // swap buffer cannot be made and the device is lost); through ANGLE on Vulkan every frame
  // presents.
  args.push(
    ...(webgpu
      ? ["--enable-unsafe-webgpu", "--use-angle=vulkan", "--enable-features=Vulkan,VulkanFromANGLE,DefaultANGLEVulkan"]
      : ["--disable-gpu"]),
  );
  return chromium.launch({ executablePath: browserPath, headless: true, args });
}

/// Opens `hash` and waits for the first frame; returns the page.
async function open(context, base, hash) {
  const page = await context.newPage();
  const problems = [];
  page.on("pageerror", (e) => problems.push(e.message));
  await page.goto(`${base}/${hash}`);
  try {
    await page.waitForFunction(() => document.body.dataset.state !== "loading", null, {
      timeout: READY_MS,
    });
  } catch (e) {
    throw new Error(`${hash}: the page never left "loading" (${problems.join("; ") || e.message})`);
  }
  const state = await page.evaluate(() => document.body.dataset.state);
  if (state !== "ready") {
    const error = await page.textContent("#error");
    throw new Error(`${hash}: the page says ${state}: ${error} ${problems.join("; ")}`);
  }
  return page;
}

const text = (page, selector) => page.textContent(selector).then((t) => t.trim());

/// Waits until the page has drawn another frame after `action`.
async function nextFrame(page, action) {
  const before = await page.evaluate(() => Number(document.body.dataset.frames));
  await action();
  await page.waitForFunction((n) => Number(document.body.dataset.frames) > n, before, {
    timeout: READY_MS,
  });
}

/// The CSS pixel of world point (x, y) on the page's canvas.
async function pixelOf(page, [x, y]) {
  const [px, py, pw, ph] = (await page.evaluate(() => document.body.dataset.plot)).split(" ").map(Number);
  const [x0, y0, x1, y1] = (await page.evaluate(() => document.body.dataset.view)).split(" ").map(Number);
  const box = await page.locator("#view").boundingBox();
  const scale = box.width / (await page.evaluate(() => document.getElementById("view").width));
  const cx = px + ((x - x0) / (x1 - x0)) * pw;
  const cy = py + (1 - (y - y0) / (y1 - y0)) * ph;
  return [box.x + cx * scale, box.y + cy * scale];
}

function expect(condition, message) {
  if (!condition) throw new Error(message);
}

async function outcomes(context, base, backend) {
  const trapped = await open(context, base, "#scene=sarog&mode=conventional");
  expect((await text(trapped, "#backend")) === backend, `#backend is "${await text(trapped, "#backend")}", not ${backend}`);
  const outcome = await text(trapped, "#outcome");
  expect(outcome.startsWith("trapped"), `conventional sarog: #outcome is "${outcome}"`);
  await trapped.close();
  const reached = await open(context, base, "#scene=sarog&mode=vortex&direction=cw");
  const vortex = await text(reached, "#outcome");
  expect(vortex.startsWith("reached"), `vortex cw sarog: #outcome is "${vortex}"`);
  await reached.close();
  // The escape list is the library's, and the link's escape= sets it: guided APF leaves the U.
  const guided = await open(context, base, "#scene=u-trap&mode=conventional&escape=guided");
  const escapes = await guided.evaluate(() => [...document.getElementById("escape").options].map((o) => o.value));
  expect(escapes.join(",") === "none,random-walk,guided", `the escape list holds ${escapes}`);
  const chosen = await guided.evaluate(() => document.getElementById("escape").value);
  expect(chosen === "guided", `the escape list shows ${chosen}, not guided`);
  const left = await text(guided, "#outcome");
  expect(left.startsWith("reached"), `conventional+guided u-trap: #outcome is "${left}"`);
  // The robot list is the library's too; the unicycle drops the escape it cannot take, and the
  // edited scene's link carries its model.
  const models = await guided.evaluate(() => [...document.getElementById("robot").options].map((o) => o.value));
  expect(models.join(",") === "point,unicycle", `the robot list holds ${models}`);
  await nextFrame(guided, () => guided.selectOption("#robot", "unicycle"));
  const escape = await guided.evaluate(() => document.getElementById("escape").value);
  expect(escape === "none", `with a unicycle the escape list shows ${escape}, not none`);
  const toml = new URLSearchParams((await guided.evaluate(() => location.hash)).slice(1)).get("toml");
  const written = Buffer.from(toml ?? "", "base64url").toString("utf8");
  expect(written.includes('model = "unicycle"'), `the link's scene has no unicycle: ${written}`);
  await guided.close();
}

async function matchesRender(context, base, backend) {
  const page = await open(context, base, "#scene=sarog&size=1280x800");
  // The outcome box is the viewer's own; render has none.
  await nextFrame(page, () => page.keyboard.press("t"));
  mkdirSync(outDir, { recursive: true });
  // The page's own PNG of the view (the `i` key), which also checks the download.
  const png = join(outDir, `page-png-${backend}.png`);
  const [download] = await Promise.all([page.waitForEvent("download", { timeout: READY_MS }), page.keyboard.press("i")]);
  expect(download.suggestedFilename() === "vortex-apf-sarog.png", `the PNG is offered as ${download.suggestedFilename()}`);
  await download.saveAs(png);
  const shots = [["the page's PNG", png]];
  // The canvas as the screen shows it. Chromium's screenshots see a WebGL2 canvas, not a
  // WebGPU one on this compositor (they come back blank), so only WebGL2's is compared.
  if (backend === "webgl2") {
    const screen = join(outDir, `canvas-${backend}.png`);
    const box = await page.locator("#view").boundingBox();
    await page.screenshot({ path: screen, clip: { x: Math.round(box.x), y: Math.round(box.y), width: 1280, height: 800 } });
    shots.push(["the canvas on screen", screen]);
  }
  await page.close();
  // The page's grid is half the canvas's resolution, as in the desktop viewer.
  const rendered = join(outDir, "render-sarog-1280x800.png");
  if (!existsSync(rendered)) {
    execFileSync(cli, ["--scene", "sarog", "render", "--size", "1280x800", "--grid", "640x400", "--out", rendered], { stdio: "pipe" });
  }
  for (const [what, shot] of shots) {
    const diff = shot.replace(/\.png$/, ".diff.png");
    try {
      execFileSync(cli, ["compare", rendered, shot, "--threshold", FLIP_THRESHOLD, "--diff", diff], { stdio: "pipe" });
    } catch (e) {
      throw new Error(`${backend}: ${what} differs from render: ${String(e.stderr ?? e.message).trim()} (images in ${outDir})`);
    }
    rmSync(diff, { force: true });
  }
}

/// Obstacle 2 sits on the start-goal line; dragged off it, the conventional robot gets through.
async function dragFrees(context, base) {
  const page = await open(context, base, "#scene=sarog&mode=conventional&size=800x800");
  const from = await pixelOf(page, [200, 200]);
  const to = await pixelOf(page, [235, 245]);
  await page.mouse.move(...from);
  await page.mouse.down();
  await page.mouse.move(...to, { steps: 12 });
  // The first frame after the release shows the final scene (and writes its link).
  await nextFrame(page, () => page.mouse.up());
  const outcome = await text(page, "#outcome");
  expect(outcome.startsWith("reached"), `after the drag #outcome is "${outcome}"`);
  const hash = await page.evaluate(() => location.hash);
  const toml = new URLSearchParams(hash.slice(1)).get("toml");
  expect(toml, `after the drag the link has no toml=: ${hash}`);
  const scene = Buffer.from(toml, "base64url").toString("utf8");
  const centers = [...scene.matchAll(/center = \[([-\d.e]+), ([-\d.e]+)\]/g)].map((m) => [Number(m[1]), Number(m[2])]);
  const moved = centers[1];
  expect(moved && Math.hypot(moved[0] - 235, moved[1] - 245) < 2, `obstacle 2 in the link's toml= is at ${moved}, not near (235, 245)`);
  // The link itself reopens the moved scene.
  const again = await open(context, base, hash);
  expect((await text(again, "#outcome")).startsWith("reached"), "the link after the drag does not reopen the freed scene");
  await again.close();
  await page.close();
}

/// A moving scene's link opens paused at its instant and keeps it; space plays on and the
/// instant in the link moves with the clock.
async function playsTime(context, base) {
  const page = await open(context, base, "#scene=crossing&time=7.5");
  const time = async () => Number(new URLSearchParams((await page.evaluate(() => location.hash)).slice(1)).get("time"));
  expect((await time()) === 7.5, `a link at time=7.5 shows time=${await time()}`);
  await nextFrame(page, () => page.keyboard.press(" "));
  await page.waitForFunction(() => Number(new URLSearchParams(location.hash.slice(1)).get("time")) > 7.6, null, {
    timeout: READY_MS,
  });
  await page.close();
}

/// A scene file dropped on the page opens; `w` offers the scene back as TOML.
async function dropAndSave(context, base) {
  const page = await open(context, base, "#scene=sarog&mode=conventional");
  // The paper's scene with obstacle 2 moved off the start-goal line: conventional APF gets through.
  const scene = readFileSync(join(root, "assets/scenes/sarog.toml"), "utf8")
    .replace('mode = "vortex"', 'mode = "conventional"')
    .replace("center = [200.0, 200.0]", "center = [240.0, 250.0]")
    .replace('name = "sarog"', 'name = "dropped"');
  await nextFrame(page, () =>
    page.evaluate((text) => {
      const data = new DataTransfer();
      data.items.add(new File([text], "dropped.toml", { type: "text/plain" }));
      document.body.dispatchEvent(new DragEvent("drop", { dataTransfer: data, bubbles: true, cancelable: true }));
    }, scene),
  );
  const outcome = await text(page, "#outcome");
  expect(outcome.startsWith("reached"), `after dropping a freed scene #outcome is "${outcome}" (${await text(page, "#error")})`);
  const [download] = await Promise.all([page.waitForEvent("download", { timeout: READY_MS }), page.keyboard.press("w")]);
  expect(download.suggestedFilename() === "dropped-edited.toml", `the scene is offered as ${download.suggestedFilename()}`);
  const saved = readFileSync(await download.path(), "utf8");
  expect(/center = \[240\.0, 250\.0\]/.test(saved), `the saved scene lacks the dropped obstacle:\n${saved}`);
  await page.close();
}

async function brokenLinks(context, base) {
  // "not toml [" in base64url.
  const page = await open(context, base, "#toml=bm90IHRvbWwgWw&mode=conventional");
  const error = await text(page, "#error");
  expect(error.startsWith("link toml="), `a broken toml= shows "${error}"`);
  expect(!error.includes("\n"), `the error is more than one line: ${error}`);
  expect((await page.evaluate(() => document.getElementById("scene").value)) === "sarog", "the default scene is not selected");
  const outcome = await text(page, "#outcome");
  expect(outcome.startsWith("reached"), `the default scene's outcome is "${outcome}"`);
  await page.close();
  // Other parts a link may get wrong say so the same way.
  for (const [hash, says] of [
    ["#scene=nowhere", "link scene=: unknown scene `nowhere`"],
    ["#scene=u-trap&size=0x4", "link size= 0x4"],
  ]) {
    const other = await open(context, base, hash);
    const message = await text(other, "#error");
    expect(message.startsWith(says), `${hash} shows "${message}"`);
    await other.close();
  }
}

/// The README's figures: time to ready on a cold load, frame time while dragging at 1280x800.
async function measure(context, base, backend) {
  const page = await open(context, base, "#scene=sarog&size=1280x800");
  const ready = await page.evaluate(() => Number(document.body.dataset.readyMs));
  const home = await pixelOf(page, [200, 200]);
  await page.mouse.move(...home);
  await page.mouse.down();
  const figures = () => {
    const d = document.body.dataset;
    return [performance.now(), Number(d.frames), Number(d.busyMs), Number(d.fieldMs)];
  };
  const start = await page.evaluate(figures);
  const seconds = 5;
  for (let k = 0; ; k++) {
    const a = 0.15 * k;
    await page.mouse.move(home[0] + 30 * Math.cos(a), home[1] + 30 * Math.sin(a));
    await page.waitForTimeout(4);
    if ((await page.evaluate(() => performance.now())) - start[0] > seconds * 1000) break;
  }
  const end = await page.evaluate(figures);
  await page.mouse.up();
  const frames = end[1] - start[1];
  const perFrame = (end[0] - start[0]) / frames;
  const work = (end[2] - start[2]) / frames;
  const field = (end[3] - start[3]) / frames;
  console.log(`${backend}: ready ${(ready / 1000).toFixed(2)} s after navigation; dragging at 1280x800: ${frames} frames in ${((end[0] - start[0]) / 1000).toFixed(1)} s, ${perFrame.toFixed(1)} ms a frame (${(1000 / perFrame).toFixed(1)} frames/s), ${work.toFixed(1)} ms of it the page's own work, ${field.toFixed(1)} ms of that the field`);
  await page.close();
}

const server = await serve();
const base = `http://127.0.0.1:${server.address().port}`;
let failures = 0;
for (const [backend, webgpu] of [["webgpu", true], ["webgl2", false]]) {
  const browser = await launch(webgpu);
  const context = await browser.newContext({ viewport: { width: 1400, height: 1000 }, deviceScaleFactor: 1 });
  const checks = bench
    ? [["figures", () => measure(context, base, backend)]]
    : [
        ["outcomes and backend", () => outcomes(context, base, backend)],
        ["canvas equals render", () => matchesRender(context, base, backend)],
        ["drag frees the robot, link holds it", () => dragFrees(context, base)],
        ["broken links fall back", () => brokenLinks(context, base)],
        ["dropped scene opens, scene saves", () => dropAndSave(context, base)],
        ["a moving scene plays, its link holds the time", () => playsTime(context, base)],
      ];
  for (const [name, check] of checks) {
    const began = Date.now();
    try {
      await check();
      console.log(`ok   ${backend}: ${name} (${((Date.now() - began) / 1000).toFixed(1)} s)`);
    } catch (e) {
      failures++;
      console.log(`FAIL ${backend}: ${name}: ${e.message}`);
    }
  }
  await browser.close();
}
server.close();
if (failures > 0) fail(`${failures} check(s) failed`);
console.log("browser tests: all passed");
