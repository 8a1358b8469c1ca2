// Drives echelon monitor's page in Debian's headless Chromium (puppeteer-core, pinned in
// package-lock.json, pointed at /usr/bin/chromium) the way a user does, and checks what the
// page shows. Exits 1 naming the first thing that is wrong; prints a JSON summary.
//   node drive_page.mjs live URL OUT_DIR ROBOTS   a running fleet: robots appear and move,
//       updates come at least 10 times a second, a formation switch clicked on the page is
//       accepted and comes in force, a link change is answered, bad requests get reasons
//   node drive_page.mjs replay URL OUT_DIR        a results folder: the slider moves the fleet
// Screenshots: OUT_DIR/monitor-live.png, OUT_DIR/monitor-replay.png.
import puppeteer from "puppeteer-core";

const [mode, url, out, robotsText] = process.argv.slice(2);
const summary = { mode };
const fail = async (what) => {
  console.error(`drive_page: ${what}`);
  await browser?.close();
  process.exit(1);
};
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  headless: true,
  // Root in a container or namespace: no sandbox; no GPU here.
  args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
});
const page = await browser.newPage();
await page.setViewport({ width: 1400, height: 900 });
const errors = [];
page.on("pageerror", (e) => errors.push(String(e)));
await page.goto(url, { waitUntil: "load" });
const monitor = () => page.evaluate(() => JSON.parse(JSON.stringify(window.echelonMonitor)));

if (mode === "live") {
  const robots = Number(robotsText);
  await page.waitForFunction((n) => window.echelonMonitor.frames > 5 && window.echelonMonitor.last?.robots?.length === n,
                             { timeout: 30000 }, robots).catch(() => fail(`no ${robots} robots on the page within 30 s`));
  // The robots move: positions a second and a half apart, once the leader is under way (from rest
  // it covered 0.3 m in a CI run's first 1.5 s; at its 0.5 m/s, 0.75 m).
  await page.waitForFunction(() => window.echelonMonitor.last.t > 3, { timeout: 30000 })
    .catch(() => fail("the run's time never passed 3 s on the page"));
  const a = await monitor();
  await sleep(1500);
  const b = await monitor();
  const moved = a.last.robots.map((r, i) => Math.hypot(b.last.robots[i].x - r.x, b.last.robots[i].y - r.y));
  summary.moved_m = moved;
  if (!(Math.max(...moved) > 0.3)) await fail(`the robots did not move: ${moved}`);
  // The update rate over 3 s, as the page received them.
  const f0 = (await monitor()).frames;
  await sleep(3000);
  summary.updates_per_s = ((await monitor()).frames - f0) / 3;
  if (summary.updates_per_s < 10) await fail(`${summary.updates_per_s} updates a second (at least 10 wanted)`);
  // The drawing: the fleet's canvas is not blank.
  const inked = await page.evaluate(() => {
    const c = document.getElementById("world"), g = c.getContext("2d");
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4) if (d[i] + d[i + 1] + d[i + 2] > 200) n++;
    return n;
  });
  if (inked < 200) await fail(`the fleet's canvas is nearly blank (${inked} bright pixels)`);
  // Switch the formation on the page: the manager's answer is shown, the plan comes in force.
  await page.waitForFunction(() => [...document.querySelectorAll("#shape option")].some((o) => o.value === "wedge"),
                             { timeout: 15000 }).catch(() => fail("the page never listed the shape 'wedge'"));
  await page.select("#shape", "wedge");
  await page.click("#switch");
  await page.waitForFunction(() => window.echelonMonitor.answers.some((x) => x.id === "formation-answer"),
                             { timeout: 15000 }).catch(() => fail("no answer to the formation switch"));
  const switched = (await monitor()).answers.find((x) => x.id === "formation-answer");
  summary.formation_answer = switched;
  if (!switched.ok || !switched.text.includes("formation 'wedge'")) await fail(`switch refused: ${switched.text}`);
  await page.waitForFunction(() => window.echelonMonitor.last?.plan?.shape === "wedge", { timeout: 15000 })
    .catch(() => fail("the plan in force never became the wedge"));
  // Slow the links into robot 2 on the page: robot 2 answers.
  await page.select("#net-to", "2");
  await page.$eval("#net-delay", (e) => (e.value = "40"));
  await page.$eval("#net-loss", (e) => (e.value = "0.1"));
  await page.click("#net-form button");
  await page.waitForFunction(() => window.echelonMonitor.answers.some((x) => x.id === "net-answer"), { timeout: 15000 })
    .catch(() => fail("no answer to the link change"));
  const net = (await monitor()).answers.find((x) => x.id === "net-answer");
  summary.net_answer = net;
  if (!net.ok || !net.text.includes("robot 2: accepted")) await fail(`link change not accepted: ${net.text}`);
  // Bad requests (as a script could send them) get their reason and change nothing.
  summary.refusals = await page.evaluate(async () => {
    const post = async (u, b, type = "application/json") => {
      const r = await fetch(u, { method: "POST", headers: { "Content-Type": type }, body: typeof b === "string" ? b : JSON.stringify(b) });
      return [r.status, await r.json()];
    };
    return [await post("/api/formation", { shape: "hexagon" }), await post("/api/formation", { shape: "wedge", at: -3 }),
            await post("/api/formation", "{not json"), await post("/api/net", { delay_ms: 10, loss: 1.5 }),
            await post("/api/net", { delay_ms: null, loss: 0 }), await post("/api/net", { to: "two", delay_ms: 1, loss: 0 }),
            // What a page of another site could send without asking: plain text.
            await post("/api/formation", JSON.stringify({ shape: "column" }), "text/plain")];
  });
  const want = [[200, "unknown formation 'hexagon'"], [400, "at: a sim time in s, >= 0"], [400, "not a JSON object"],
                [400, "loss: is a probability"], [400, "delay_ms: required"], [400, "to: a robot id"],
                [415, "a control request is JSON"]];
  for (const [i, [status, text]] of want.entries()) {
    const [got, body] = summary.refusals[i];
    if (got !== status || !body.reason.includes(text) || body.accepted === true)
      await fail(`bad request ${i}: ${got} ${JSON.stringify(body)} (wanted ${status}, "${text}")`);
  }
  // The followers re-forming into the wedge, a few seconds after the switch.
  await sleep(4000);
  await page.screenshot({ path: `${out}/monitor-live.png` });
} else if (mode === "replay") {
  await page.waitForFunction(() => window.echelonMonitor.frames > 0 && window.echelonMonitor.last, { timeout: 20000 })
    .catch(() => fail("the replay never showed a frame"));
  const frames = (await monitor()).frames;
  const t0 = (await monitor()).last.t;
  await page.$eval("#slider", (s) => { s.value = String(Math.floor(Number(s.max) / 2)); s.dispatchEvent(new Event("input")); });
  const mid = await monitor();
  summary.frames = frames;
  summary.t_first = t0;
  summary.t_middle = mid.last.t;
  if (!(mid.last.t > t0 + 1)) await fail(`the slider did not move the replay (t ${t0} -> ${mid.last.t})`);
  if (!mid.last.robots.length) await fail("no robots in the replay");
  await page.screenshot({ path: `${out}/monitor-replay.png` });
} else {
  await fail(`mode '${mode}': live or replay`);
}
if (errors.length) await fail(`the page threw: ${errors.join("; ")}`);
await browser.close();
console.log(JSON.stringify(summary));
