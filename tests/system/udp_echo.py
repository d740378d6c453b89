#!/usr/bin/python3
"""A UDP echo to measure a link from outside its emulator (tests/system/link_emulator_test.sh).

  udp_echo.py serve PORT                     echo every datagram back, until killed
  udp_echo.py probe HOST PORT N INTERVAL_MS [SIZE]
      send N datagrams of SIZE bytes (at least 16), INTERVAL_MS apart (0: back to back), wait
      2 s for the last replies; print one JSON line: sent, received, rtt_ms median / p99 / max,
      reordered (replies that came after a later one), span_ms (first send to last reply)."""
import json
import socket
import struct
import sys
import threading
import time


def serve(port):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("0.0.0.0", port))
    while True:
        data, peer = s.recvfrom(65535)
        s.sendto(data, peer)


def probe(host, port, n, interval_ms, size):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.connect((host, port))
    s.settimeout(0.2)
    rtts, order = {}, []
    done = threading.Event()
    last_reply = [0.0]

    def receive():
        while not done.is_set():
            try:
                data = s.recv(65535)
            except socket.timeout:
                continue
            now = time.monotonic_ns()
            seq, sent = struct.unpack_from("!QQ", data)
            rtts[seq] = (now - sent) / 1e6
            order.append(seq)
            last_reply[0] = now

    t = threading.Thread(target=receive, daemon=True)
    t.start()
    start = time.monotonic_ns()
    pad = b"\0" * max(0, size - 16)
    for seq in range(n):
        due = start + int(seq * interval_ms * 1e6)
        while time.monotonic_ns() < due:
            time.sleep(max(0.0, (due - time.monotonic_ns()) / 1e9 - 0.0002))
        s.send(struct.pack("!QQ", seq, time.monotonic_ns()) + pad)
    deadline = time.monotonic() + 2.0
    while time.monotonic() < deadline and len(rtts) < n:
        time.sleep(0.01)
    done.set()
    t.join()
    values = sorted(rtts.values())
    reordered, latest = 0, -1
    for seq in order:
        reordered += seq < latest
        latest = max(latest, seq)
    q = lambda p: values[min(len(values) - 1, int(p * (len(values) - 1)))] if values else None
    print(json.dumps({"sent": n, "received": len(values), "rtt_ms": {"median": q(0.5), "p99": q(0.99),
                      "max": values[-1] if values else None}, "reordered": reordered,
                      "span_ms": (last_reply[0] - start) / 1e6 if values else None}))


if __name__ == "__main__":
    if sys.argv[1] == "serve":
        serve(int(sys.argv[2]))
    else:
        probe(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), float(sys.argv[5]),
              int(sys.argv[6]) if len(sys.argv) > 6 else 16)
