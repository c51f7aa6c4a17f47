//! The viewer page in a real browser: Debian's chromium driven through
//! chromedriver (WebDriver), over `file://` and through `hilight view`.
//! Screenshots go to `target/viewer-screenshots/`.

mod common;

use common::{path, run, unavailable};
use fantoccini::actions::{InputSource, KeyAction, KeyActions, MouseActions, PointerAction};
use fantoccini::{Client, ClientBuilder, Locator};
use hilight::film::ToneMap;
use hilight::scene::Curve;
use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const TIMELINE: &str = r#"{
  "name": "vb", "frames": 6, "fps": 24, "resolution": [64, 48], "samples": 1, "ambient": 0.05,
  "camera": {"type": "orthographic", "eye": [0, 0, 5], "target": [0, 0, 0], "height": 2.5},
  "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "aluminum"}],
  "lights": [{"type": "directional", "keys": [{"frame": 1, "azimuth": 110, "elevation": 10},
                                              {"frame": 6, "azimuth": 150, "elevation": 10}]}],
  "models": ["lambert", "phong", "blinn-phong", "torrance-sparrow"],
  "output": {"exr": "half", "png": true, "tonemap": "filmic"}
}"#;

/// The tools, or why the test cannot run.
fn tools() -> Option<(PathBuf, PathBuf)> {
    let find = |names: &[&str]| {
        names
            .iter()
            .find_map(|name| hilight::output::movie::find_program(name))
    };
    let (Some(browser), Some(driver)) = (
        find(&["chromium", "chromium-browser"]),
        find(&["chromedriver"]),
    ) else {
        unavailable(
            "chromium and chromedriver are not on PATH (apt-get install chromium chromium-driver)",
        );
        return None;
    };
    Some((browser, driver))
}

fn free_port() -> u16 {
    TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port()
}

/// chromedriver on a free port, killed on drop.
struct Driver {
    child: Child,
    port: u16,
}

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start_driver(driver: &Path) -> Driver {
    let port = free_port();
    let child = Command::new(driver)
        .arg(format!("--port={port}"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "chromedriver did not start"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    Driver { child, port }
}

async fn browser(driver: &Driver, chromium: &Path, profile: &Path) -> Client {
    let capabilities = json!({
        "goog:chromeOptions": {
            "binary": path(chromium),
            "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic",
                     "--no-first-run", "--disable-background-networking",
                     "--disable-component-update", "--disable-sync",
                     "--window-size=1500,1400", format!("--user-data-dir={}", path(profile))],
        },
        "goog:loggingPrefs": {"browser": "ALL"},
    });
    let Value::Object(capabilities) = capabilities else {
        unreachable!()
    };
    ClientBuilder::new(hyper_util::client::legacy::connect::HttpConnector::new())
        .capabilities(capabilities)
        .connect(&format!("http://127.0.0.1:{}", driver.port))
        .await
        .expect("a WebDriver session")
}

/// The browser's console messages so far, from chromedriver's log endpoint.
async fn console(client: &Client, driver: &Driver) -> Vec<Value> {
    let session = client.session_id().await.unwrap().unwrap();
    let body = r#"{"type":"browser"}"#;
    let request = format!(
        "POST /session/{session}/se/log HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    );
    let reply = http(driver.port, &request);
    let json = reply.split_once("\r\n\r\n").map_or("", |(_, b)| b);
    let value: Value = serde_json::from_str(json).unwrap_or(Value::Null);
    value["value"].as_array().cloned().unwrap_or_default()
}

/// One HTTP exchange on loopback, the reply as text.
fn http(port: u16, request: &str) -> String {
    let mut stream = TcpStream::connect(("127.0.0.1", port)).unwrap();
    stream
        .set_read_timeout(Some(Duration::from_secs(10)))
        .unwrap();
    stream.write_all(request.as_bytes()).unwrap();
    let mut reply = String::new();
    let _ = stream.read_to_string(&mut reply);
    reply
}

async fn eval(client: &Client, script: &str) -> Value {
    client.execute(script, vec![]).await.unwrap()
}

async fn wait_until(client: &Client, script: &str, what: &str) {
    let started = Instant::now();
    while eval(client, script).await != Value::Bool(true) {
        assert!(
            started.elapsed() < Duration::from_secs(30),
            "timed out waiting for {what}"
        );
        tokio::time::sleep(Duration::from_millis(50)).await;
    }
}

async fn frame(client: &Client) -> u32 {
    let text = client
        .find(Locator::Id("frame"))
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    text.trim().parse().unwrap()
}

async fn press(client: &Client, key: char) {
    let keys = KeyActions::new("keyboard".into())
        .then(KeyAction::Down { value: key })
        .then(KeyAction::Up { value: key });
    client.perform_actions(keys).await.unwrap();
}

async fn screenshot(client: &Client, name: &str) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/viewer-screenshots");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join(name), client.screenshot().await.unwrap()).unwrap();
}

/// The picture pixel the readout names after the pointer moved over
/// picture pixel (px, py) of cell `cell`, and the readout's rows.
async fn hover(
    client: &Client,
    cell: usize,
    px: i64,
    py: i64,
) -> ((usize, usize), Vec<Vec<String>>) {
    // From the picture pixel to CSS pixels from the canvas's centre.
    let scale = eval(client, "return window.hilightViewer.state.scale").await;
    let scale = scale.as_f64().unwrap();
    let size = format!(
        "const c = document.querySelector(\"canvas[data-cell='{cell}']\"); return [c.width, c.height]"
    );
    let size = eval(client, &size).await;
    let (w, h) = (size[0].as_f64().unwrap(), size[1].as_f64().unwrap());
    let dx = ((px as f64 + 0.5) * scale - w / 2.0).round();
    let dy = ((py as f64 + 0.5) * scale - h / 2.0).round();
    let canvas = client
        .find(Locator::Css(&format!("canvas[data-cell='{cell}']")))
        .await
        .unwrap();
    let mouse = MouseActions::new("mouse".into()).then(PointerAction::MoveToElement {
        element: canvas,
        duration: Some(Duration::from_millis(10)),
        x: dx,
        y: dy,
    });
    client.perform_actions(mouse).await.unwrap();
    client.release_actions().await.unwrap();
    tokio::time::sleep(Duration::from_millis(150)).await;
    let cursor = client
        .find(Locator::Id("cursor"))
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    let inside = cursor
        .split_once('(')
        .and_then(|(_, r)| r.split_once(')'))
        .unwrap()
        .0
        .to_owned();
    let (x, y) = inside.split_once(", ").unwrap();
    let rows = eval(client, "return Array.from(document.querySelectorAll('#readout tbody tr')).map(r => Array.from(r.cells).map(c => c.textContent))").await;
    let rows = (rows.as_array().unwrap().iter())
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|c| c.as_str().unwrap().to_owned())
                .collect()
        })
        .collect();
    ((x.parse().unwrap(), y.parse().unwrap()), rows)
}

/// The page's 4-significant-digit readout `shown` is the EXR's value
/// rounded to 4 significant digits (a tie may round either way).
fn same_to_4_digits(shown: &str, exr: f32) {
    let shown: f64 = shown
        .parse()
        .unwrap_or_else(|_| panic!("{shown} is a number"));
    let exact = f64::from(exr);
    let unit = match exact {
        0.0 => 0.0,
        _ => 10f64.powi(exact.abs().log10().floor() as i32 - 3),
    };
    assert!(
        (shown - exact).abs() <= unit / 2.0 * (1.0 + 1e-9),
        "readout {shown} against the EXR's {exact}"
    );
}

fn render_fixture(dir: &Path) -> PathBuf {
    let timeline = dir.join("vb.json");
    std::fs::write(&timeline, TIMELINE).unwrap();
    let out = dir.join("out");
    let rendered = run(&["render", path(&timeline), "--out", path(&out), "--quiet"]);
    assert!(rendered.status.success(), "{}", common::stderr(&rendered));
    assert!(out.join("index.html").is_file());
    out
}

/// Loads the page at `url` and checks what a person does with it.
async fn exercise(client: &Client, driver: &Driver, url: &str, out: &Path, shot: &str) {
    client.goto(url).await.unwrap();
    wait_until(
        client,
        "return !!(window.hilightViewer && window.hilightViewer.loaded)",
        "every frame",
    )
    .await;
    let first_ms = eval(client, "return window.hilightViewer.firstFrameMs").await;
    eprintln!("{url}: frame 1 shown after {first_ms} ms");
    assert!(
        first_ms.as_f64().unwrap() < 1000.0,
        "frame 1 within 1 s: {first_ms}"
    );
    assert_eq!(frame(client).await, 1);
    screenshot(client, &format!("{shot}-loaded.png")).await;

    // Space plays, Space pauses, → steps one frame.
    press(client, ' ').await;
    tokio::time::sleep(Duration::from_millis(400)).await;
    press(client, ' ').await;
    let playing = eval(client, "return window.hilightViewer.state.playing").await;
    assert_eq!(playing, Value::Bool(false));
    let played = frame(client).await;
    assert_ne!(played, 1, "Space made the frame advance");
    press(client, '\u{E014}').await;
    tokio::time::sleep(Duration::from_millis(150)).await;
    assert_eq!(
        frame(client).await,
        played % 6 + 1,
        "→ steps one frame (looping)"
    );
    let shown_frame = frame(client).await;

    // The readout equals the EXR's values, every model, at pixels on the
    // sphere, on its rim and off it.
    let exr = out.join(format!("exr/vb.{shown_frame:04}.exr"));
    let (channels, (width, _)) = common::exr::channels(&exr);
    let models = ["lambert", "phong", "blinn-phong", "torrance-sparrow"];
    for (px, py) in [(32, 24), (41, 20), (50, 24), (1, 1)] {
        let ((x, y), rows) = hover(client, 1, px, py).await;
        let aimed = (px as usize, py as usize);
        assert_eq!((x, y), aimed, "the pointer is over the pixel aimed at");
        assert_eq!(rows.len(), models.len());
        for (row, model) in rows.iter().zip(models) {
            assert_eq!(row[0], model);
            for (c, channel) in ["R", "G", "B"].iter().enumerate() {
                let value = channels[&format!("{model}.{channel}")][y * width + x];
                same_to_4_digits(&row[1 + c], value);
            }
        }
    }

    // Lowering the exposure one stop changes what is shown as the tone
    // curve says (filmic, sRGB, 8 bits), here at the rim of Torrance-Sparrow.
    // The brightest pixel whose neighbours are lit too, so that the
    // pointer landing a pixel off still finds the highlight.
    let red = &channels["torrance-sparrow.R"];
    let height = red.len() / width;
    let lit_around = |p: usize| {
        let (x, y) = (p % width, p / width);
        if x == 0 || y == 0 || x + 1 == width || y + 1 == height {
            return 0.0;
        }
        (0..9)
            .map(|k| red[(y + k / 3 - 1) * width + x + k % 3 - 1])
            .fold(f32::MAX, f32::min)
    };
    let brightest = (0..red.len())
        .max_by(|&a, &b| lit_around(a).total_cmp(&lit_around(b)))
        .unwrap();
    let (bx, by) = ((brightest % width) as i64, (brightest / width) as i64);
    let ((x, y), _) = hover(client, 3, bx, by).await;
    let linear = |channel: &str| channels[&format!("torrance-sparrow.{channel}")][y * width + x];
    let rgb = glam::Vec3::new(linear("R"), linear("G"), linear("B"));
    let shown = |exposure: f32| {
        ToneMap {
            exposure,
            curve: Curve::Filmic,
        }
        .apply(rgb)
    };
    let read = format!("return window.hilightViewer.shown(3, {x}, {y})");
    assert_eq!(eval(client, &read).await, json!(shown(0.0)));
    press(client, '-').await;
    press(client, '-').await;
    tokio::time::sleep(Duration::from_millis(200)).await;
    let stops = eval(client, "return window.hilightViewer.state.exposure").await;
    assert_eq!(stops.as_f64(), Some(-1.0));
    assert_eq!(eval(client, &read).await, json!(shown(-1.0)));
    assert_ne!(
        shown(-1.0),
        shown(0.0),
        "the test pixel must tell the exposures apart"
    );
    // And the canvas on screen shows the same code, magnified or not.
    let on_screen = format!(
        "const c = document.querySelector(\"canvas[data-cell='3']\"); const s = window.hilightViewer.state.scale; return Array.from(c.getContext('2d').getImageData(Math.floor(({x} + 0.5) * s), Math.floor(({y} + 0.5) * s), 1, 1).data.slice(0, 3))"
    );
    assert_eq!(eval(client, &on_screen).await, json!(shown(-1.0)));

    // Pick A and B by clicking, then flip between them with F.
    let cell = |i: usize| format!("canvas[data-cell='{i}']");
    client
        .find(Locator::Css(&cell(1)))
        .await
        .unwrap()
        .click()
        .await
        .unwrap();
    let shift_click = format!(
        "const c = document.querySelector(\"{}\"); c.dispatchEvent(new MouseEvent('mousedown', {{bubbles: true, shiftKey: true}})); window.dispatchEvent(new MouseEvent('mouseup', {{bubbles: true}}));",
        cell(3)
    );
    eval(client, &shift_click).await;
    tokio::time::sleep(Duration::from_millis(150)).await;
    let showing = || async {
        client
            .find(Locator::Id("ab-showing"))
            .await
            .unwrap()
            .text()
            .await
            .unwrap()
    };
    assert_eq!(showing().await, "A: phong");
    let centre = &format!(
        "const c = document.getElementById('ab'); return Array.from(c.getContext('2d').getImageData(Math.floor(({bx} + 0.5) * window.hilightViewer.state.scale), Math.floor(({by} + 0.5) * window.hilightViewer.state.scale), 1, 1).data.slice(0, 3))"
    );
    let cell_centre = |i: usize| {
        format!(
            "const c = document.querySelector(\"canvas[data-cell='{i}']\"); return Array.from(c.getContext('2d').getImageData(Math.floor(({bx} + 0.5) * window.hilightViewer.state.scale), Math.floor(({by} + 0.5) * window.hilightViewer.state.scale), 1, 1).data.slice(0, 3))"
        )
    };
    assert_eq!(
        eval(client, centre).await,
        eval(client, &cell_centre(1)).await
    );
    press(client, 'f').await;
    tokio::time::sleep(Duration::from_millis(150)).await;
    assert_eq!(showing().await, "B: torrance-sparrow");
    assert_eq!(
        eval(client, centre).await,
        eval(client, &cell_centre(3)).await
    );
    assert_ne!(
        eval(client, &cell_centre(1)).await,
        eval(client, &cell_centre(3)).await,
        "the flip pixel differs between A and B"
    );
    screenshot(client, &format!("{shot}-flipped.png")).await;

    let errors: Vec<Value> = (console(client, driver).await.into_iter())
        .filter(|entry| entry["level"] == "SEVERE")
        .collect();
    assert!(errors.is_empty(), "console errors: {errors:?}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_viewer_plays_flips_and_reads_the_exr_values_in_a_real_browser() {
    let Some((chromium, chromedriver)) = tools() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = render_fixture(dir.path());
    let driver = start_driver(&chromedriver);
    let client = browser(&driver, &chromium, &dir.path().join("profile")).await;

    let file_url = format!("file://{}", path(&out.join("index.html")));
    exercise(&client, &driver, &file_url, &out, "file").await;

    // The same page through `hilight view`, which serves nothing outside DIR.
    let mut server = common::hilight(&["view", path(&out)])
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(server.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let url = line.split_whitespace().last().unwrap().to_owned();
    assert!(url.starts_with("http://127.0.0.1:"), "{line}");
    std::fs::write(dir.path().join("secret.txt"), "outside").unwrap();
    let port: u16 = url
        .trim_end_matches('/')
        .rsplit(':')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    for outside in [
        "/../secret.txt",
        "/viewer/../../secret.txt",
        "/%2e%2e/secret.txt",
    ] {
        let reply = http(
            port,
            &format!("GET {outside} HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n"),
        );
        assert!(reply.starts_with("HTTP/1.1 404"), "{outside}: {reply}");
        assert!(!reply.contains("outside"));
    }
    exercise(&client, &driver, &url, &out, "served").await;
    client.close().await.unwrap();
    let _ = server.kill();
    let _ = server.wait();
}
