// Decodes a levyswarm-mav-emulator dump ("rx HEX" / "tx HEX" lines, one datagram each) with
// node-mavlink, an implementation nobody on this project wrote, and prints one JSON summary:
// per direction the frames it accepted (its own CRC_EXTRA table), rejected, and decoded.
const fs = require("fs");
const { MavLinkPacketSplitter, MavLinkPacketParser, MSG_ID_MAGIC_NUMBER, minimal, common } = require("node-mavlink");

const REGISTRY = { ...minimal.REGISTRY, ...common.REGISTRY };

function decode(datagrams) {
  return new Promise((resolve) => {
    const splitter = new MavLinkPacketSplitter({}, { onCrcError: () => {} });
    const parser = splitter.pipe(new MavLinkPacketParser());
    const out = { datagrams: datagrams.length, valid: 0, invalid: 0, unknown: 0, by_name: {}, last: {}, v2: 0 };
    parser.on("data", (packet) => {
      const clazz = REGISTRY[packet.header.msgid];
      if (packet.header.magic === 0xfd) out.v2++;
      if (!clazz) return;
      const data = packet.protocol.data(packet.payload, clazz);
      const name = clazz.MSG_NAME;
      out.by_name[name] = (out.by_name[name] || 0) + 1;
      const fields = { sysid: packet.header.sysid, compid: packet.header.compid };
      for (const k of Object.keys(data)) fields[k] = typeof data[k] === "bigint" ? Number(data[k]) : data[k];
      out.last[name] = fields;
    });
    parser.on("end", () => {
      out.valid = splitter.validPackages;
      out.invalid = splitter.invalidPackages;
      out.unknown = splitter.unknownPackagesCount;
      resolve(out);
    });
    for (const d of datagrams) splitter.write(Buffer.from(d, "hex"));
    splitter.end();
  });
}

async function main() {
  const lines = fs.readFileSync(process.argv[2], "utf8").split("\n").filter((l) => l.length > 3);
  const rx = lines.filter((l) => l.startsWith("rx ")).map((l) => l.slice(3));
  const tx = lines.filter((l) => l.startsWith("tx ")).map((l) => l.slice(3));
  const magic = {};
  for (const id of [0, 20, 22, 30, 36, 69, 132]) magic[id] = MSG_ID_MAGIC_NUMBER[id];
  console.log(JSON.stringify({ rx: await decode(rx), tx: await decode(tx), magic }));
}

main();
