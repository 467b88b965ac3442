// hairvtk serve: a drag on the view goes straight to the server's interactor, as fast as it draws.
//
// trame-vtk's remote view sends at most one mouse move every 33 ms (vtk.js's remote
// interactor style throttles them, and the page cannot set that), so the page turned the
// camera at most 30 times a second however fast the server drew. This script lays its own
// element (#hair-orbit) over the view and sends the same "viewport.mouse.interaction"
// calls that vtk.js sends, each as soon as the server has answered the last one: one
// call in flight, the newest move replacing a waiting one, presses and releases never
// dropped. The server's interactor style (the window's) turns the camera; trame-vtk's
// image stream sends the pictures. Wheel events go on to the view underneath.
//
// It also hands trame's client its messages as ArrayBuffers (see arrayBuffers below).
(function () {
  "use strict";
  const RPC = "viewport.mouse.interaction";

  // trame's client (wslink) takes its socket's messages as Blobs, and reads each one through
  // Blob.slice and Blob.arrayBuffer, twice a message. In chromium every one of those is a
  // call to the browser process: a third of the page's CPU for each picture. The first
  // message the page sends switches that socket to ArrayBuffers, each handed on wrapped in
  // the three members of Blob that wslink reads (size, slice, arrayBuffer). Messages that
  // arrive as Blobs (before the switch) go on as they are.
  class Chunk {
    constructor(buffer, start, end) {
      this.buffer = buffer;
      this.start = start;
      this.end = end;
    }

    get size() {
      return this.end - this.start;
    }

    slice(from = 0, to = this.size) {  // Blob.slice: offsets from the end when negative
      const at = (offset) => Math.min(Math.max(offset < 0 ? this.size + offset : offset, 0), this.size);
      const start = at(from);
      return new Chunk(this.buffer, this.start + start, this.start + Math.max(at(to), start));
    }

    arrayBuffer() {
      return Promise.resolve(this.buffer.slice(this.start, this.end));
    }
  }

  function arrayBuffers() {
    const send = WebSocket.prototype.send;
    WebSocket.prototype.send = function (...args) {
      if (this.url === trameUrl()) {
        WebSocket.prototype.send = send;
        const deliver = this.onmessage;
        this.binaryType = "arraybuffer";
        this.onmessage = (e) => deliver(e.data instanceof ArrayBuffer
          ? { data: new Chunk(e.data, 0, e.data.byteLength) } : e);
        document.documentElement.dataset.hairSocket = "arraybuffer";
      }
      return send.apply(this, args);
    };
  }

  function connection() {  // trame's websocket connection, null before it exists
    const trame = window.trame;
    return (trame && trame.client && trame.client.getConnection()) || null;
  }

  function trameUrl() {
    const link = connection();
    return link ? link.getUrl() : undefined;
  }

  function session() {
    const link = connection();
    return link ? link.getSession() : null;
  }

  function attach(overlay) {
    if (overlay.dataset.hairOrbit) return;
    overlay.dataset.hairOrbit = "on";
    const buttons = { 0: "buttonLeft", 1: "buttonMiddle", 2: "buttonRight" };
    const queue = [];
    let busy = false;
    let pressed = null;

    function send() {
      const link = session();
      if (busy || !queue.length || !link) return;
      busy = true;
      const [rpc, args] = queue.shift();
      link.call(rpc, args).catch(() => {}).finally(() => {
        busy = false;
        send();
      });
    }

    function view() {
      return window.trame.state.get(overlay.dataset.viewKey);
    }

    function quality(moving) {  // trame-vtk's JPEG quality and scale, as vtk.js sets them
      const data = overlay.dataset;
      const args = moving ? [data.movingQuality, data.movingRatio] : [data.stillQuality, 1];
      queue.push(["viewport.image.push.quality", [view(), ...args.map(Number)]]);
    }

    function post(action, e) {
      const box = overlay.getBoundingClientRect();
      const event = {
        view: view(), action,
        x: (e.clientX - box.left) / box.width, y: 1 - (e.clientY - box.top) / box.height,
        buttonLeft: 0, buttonMiddle: 0, buttonRight: 0,
        shiftKey: e.shiftKey, ctrlKey: e.ctrlKey, altKey: e.altKey, metaKey: e.metaKey,
      };
      if (pressed !== null) event[buttons[pressed]] = 1;
      const last = queue[queue.length - 1];
      if (action === "move" && last && last[0] === RPC && last[1][0].action === "move") {
        last[1][0] = event;  // the newest move replaces one still waiting
      } else {
        queue.push([RPC, [event]]);
      }
      send();
    }

    overlay.addEventListener("pointerdown", (e) => {
      if (pressed !== null || !(e.button in buttons)) return;
      pressed = e.button;
      overlay.setPointerCapture(e.pointerId);
      quality(true);
      post("down", e);
      e.preventDefault();
    });
    // Chromium hands pointermove to the page at most once a display frame (60 a second,
    // merging the rest); pointerrawupdate comes for every move, as the window's X events do.
    const MOVE = "onpointerrawupdate" in window ? "pointerrawupdate" : "pointermove";
    overlay.addEventListener(MOVE, (e) => {
      if (pressed !== null) post("move", e);
    });
    const release = (e) => {
      if (pressed === null || e.button !== pressed) return;
      quality(false);  // before the release: its still picture is the last
      post("up", e);
      pressed = null;
    };
    overlay.addEventListener("pointerup", release);
    overlay.addEventListener("pointercancel", (e) => {
      if (pressed !== null) {
        quality(false);
        post("up", e);
        pressed = null;
      }
    });
    overlay.addEventListener("contextmenu", (e) => e.preventDefault());
    overlay.addEventListener("wheel", (e) => {  // zoom: vtk.js's own handler, underneath
      const underneath = overlay.parentElement.querySelector("img, canvas");
      if (underneath) underneath.dispatchEvent(new WheelEvent("wheel", e));
      e.preventDefault();
    }, { passive: false });
  }

  function scan() {
    document.querySelectorAll("#hair-orbit").forEach(attach);
  }

  arrayBuffers();
  new MutationObserver(scan).observe(document.documentElement, { childList: true, subtree: true });
  scan();
})();
