#!/usr/bin/env python3
"""Writes the fuzzers' seed corpora from the repository's own examples (scripts/fuzz.sh):

  mission/     every mission of missions/ as it is, and fleet-10000 cut to 2100 followers with
               `paper` coupling (its broadcast form, past the dense limit of 2000)
  patch/       the merge patch (RFC 7396) from missions/paper.json to every other mission, and
               every JSON body of the PATCH/PUT examples in docs/api.md
  api/         every curl command of docs/api.md and examples/curl/live-edit.sh as a request
               (fuzz/request_text.hpp), with the fuzz server's token; and all of them as one session
  console/     the click of docs/api.md, a click-then-type at points over the whole console, and
               the 3-D view's tab opened, turned, panned, zoomed and clicked
  expression/  every expression string in missions/ and docs/missions.md

Usage: make_seeds.py ROOT OUT
"""
import json
import pathlib
import re
import shlex
import sys

TOKEN = "fuzz-token"          # fuzz/api_target.cpp's token
WIDTH, HEIGHT = 800, 450      # fuzz/console_target.cpp's console size


def merge_patch(old, new):
    """The RFC 7396 patch that turns `old` into `new`."""
    if not isinstance(old, dict) or not isinstance(new, dict):
        return new
    patch = {k: None for k in old if k not in new}
    for k, v in new.items():
        if k not in old:
            patch[k] = v
        elif old[k] != v:
            patch[k] = merge_patch(old[k], v)
    return patch


def curl_commands(text):
    """Each curl command line of a shell text, continuation lines joined, comments dropped."""
    text = text.replace("\\\n", " ")
    for line in text.splitlines():
        line = line.strip().lstrip("$ ").strip()
        if not line.startswith("curl "):
            continue
        try:
            yield shlex.split(line, comments=True)
        except ValueError:
            continue


def request_of(argv, root):
    method, headers, body, url = "GET", {}, "", None
    k = 1
    while k < len(argv):
        a = argv[k]
        if a == "-X":
            method = argv[k + 1]; k += 1
        elif a == "-H":
            name, _, value = argv[k + 1].partition(":")
            headers[name.strip()] = value.strip(); k += 1
        elif a in ("-d", "--data-binary", "--data"):
            body = argv[k + 1]; k += 1
            if body.startswith("@"):
                path = root / body[1:]
                body = path.read_text() if path.is_file() else ""
            if method == "GET":
                method = "POST"
        elif a in ("-o", "--max-time", "-D"):
            k += 1
        elif not a.startswith("-"):
            url = a
        k += 1
    if url is None:
        return None
    url = re.sub(r'^"|"$', "", url)
    target = re.sub(r"^(\$S|\$API|\$\{?API\}?)", "/api/v1", url)
    target = re.sub(r"\$\w+|\$\{\w+\}|\$\(.*?\)", "1", target)
    if not target.startswith("/"):
        return None
    headers.setdefault("Authorization", "Bearer " + TOKEN)
    head = [f"{method} {target}"] + [f"{n}: {v}" for n, v in headers.items()]
    return "\n".join(head) + "\n\n" + body, body, method


def main():
    root, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    corpora = {name: out / name for name in ("mission", "patch", "api", "console", "expression")}
    for d in corpora.values():
        d.mkdir(parents=True, exist_ok=True)

    def write(corpus, name, text):
        (corpora[corpus] / name).write_text(text)

    missions = sorted((root / "missions").rglob("*.json"))
    paper = json.loads((root / "missions" / "paper.json").read_text())
    expressions = set()
    for m in missions:
        text = m.read_text()
        name = str(m.relative_to(root / "missions")).replace("/", "_")
        write("mission", name, text)
        doc = json.loads(text)
        write("patch", name, json.dumps(merge_patch(paper, doc)))

        def collect(j):
            if isinstance(j, dict):
                for k, v in j.items():
                    if k == "expression" and isinstance(v, str):
                        expressions.add(v)
                    collect(v)
            elif isinstance(j, list):
                for v in j:
                    collect(v)
        collect(doc)
    broadcast = json.loads((root / "missions" / "scale" / "fleet-10000.json").read_text())
    broadcast["vehicles"]["fleet"]["count"] = 2100
    broadcast["controller"]["coupling"] = "paper"
    write("mission", "fleet-2100-paper.json", json.dumps(broadcast))
    write("patch", "fleet-2100-paper.json", json.dumps(merge_patch(paper, broadcast)))
    docs = (root / "docs" / "missions.md").read_text()
    expressions.update(e for e in re.findall(r"`([^`]*\bt\b[^`]*)`", docs)
                       if len(e) < 80 and re.search(r"[()*+]", e))
    for k, e in enumerate(sorted(expressions)):
        write("expression", f"expression-{k}", e)

    session = []
    sources = [root / "docs" / "api.md", root / "examples" / "curl" / "live-edit.sh"]
    for source in sources:
        for k, argv in enumerate(curl_commands(source.read_text())):
            r = request_of(argv, root)
            if r is None:
                continue
            text, body, method = r
            write("api", f"{source.stem}-{k}", text)
            session.append(text)
            if method in ("PATCH", "PUT") and body.lstrip().startswith("{"):
                write("patch", f"{source.stem}-{k}", body)
    write("api", "session", "\n----\n".join(session[:8]))

    click = [{"type": "mouse_down", "button": 0, "x": 120, "y": 40},
             {"type": "mouse_up", "button": 0, "x": 120, "y": 40}]
    write("console", "docs-click", json.dumps({"events": click}))
    for x in range(20, WIDTH, 60):
        for y in range(15, HEIGHT, 30):
            events = [{"type": "mouse_move", "x": x, "y": y},
                      {"type": "mouse_down", "button": 0, "x": x, "y": y},
                      {"type": "mouse_up", "button": 0, "x": x, "y": y},
                      {"type": "text", "text": "2"},
                      {"type": "key_down", "key": "Enter"},
                      {"type": "key_up", "key": "Enter"},
                      {"type": "wheel", "dx": 0, "dy": -1}]
            write("console", f"click-{x}-{y}", json.dumps({"events": events}))
    write("console", "resize", json.dumps({"events": [{"type": "resize", "width": 640, "height": 360},
                                                      {"type": "leave"}]}))
    # The 3-D view: its tab (Formation window, at the target's 800 x 450), then turning, panning
    # (right, middle, Shift + left), the wheel, the camera keys and a click in the view.
    tab, view = (115, 98), (140, 219)
    events = [{"type": "mouse_move", "x": tab[0], "y": tab[1]},
              {"type": "mouse_down", "button": 0, "x": tab[0], "y": tab[1]},
              {"type": "mouse_up", "button": 0, "x": tab[0], "y": tab[1]}]
    for button, shift in ((0, False), (1, False), (2, False), (0, True)):
        events += [{"type": "mouse_move", "x": view[0], "y": view[1]},
                   {"type": "mouse_down", "button": button, "x": view[0], "y": view[1], "shift": shift}]
        events += [{"type": "mouse_move", "x": view[0] + 15 * k, "y": view[1] - 9 * k} for k in range(1, 5)]
        events += [{"type": "mouse_up", "button": button, "x": view[0] + 60, "y": view[1] - 36}]
    events += [{"type": "mouse_move", "x": view[0], "y": view[1]}, {"type": "wheel", "dx": 0, "dy": -3}]
    for key in ("ArrowLeft", "ArrowUp", "PageUp", "PageDown", "Home"):
        events += [{"type": "key_down", "key": key}, {"type": "key_up", "key": key}]
    events += [{"type": "mouse_down", "button": 0, "x": view[0], "y": view[1]},
               {"type": "mouse_up", "button": 0, "x": view[0], "y": view[1]}]
    write("console", "view3d", json.dumps({"events": events}))


if __name__ == "__main__":
    main()
