// OMG IDL (the subset the stack's messages use: modules, structs, enums, typedefs, strings,
// bounded sequences, arrays, primitives) and an XCDR1 reader driven by it: the console decodes
// every channel with the schema the bridge advertises. Also loaded by the Node test, which
// compares it with Foxglove's decoder.
"use strict";

function parseIdl(text) {
  const src = text.replace(/\/\/.*$/gm, "").replace(/\/\*[\s\S]*?\*\//g, "").replace(/^\s*#.*$/gm, "");
  const tokens = src.match(/[A-Za-z_][A-Za-z0-9_]*|\d+|::|[{}<>;,\[\]@()=]/g) || [];
  const types = {};
  let i = 0;
  const scope = [];
  const peek = () => tokens[i];
  const next = () => tokens[i++];
  const skipAnnotation = () => {
    next();
    if (peek() === "(") {
      let depth = 0;
      do {
        const t = next();
        if (t === "(") depth += 1;
        if (t === ")") depth -= 1;
      } while (depth > 0 && i < tokens.length);
    }
  };
  const typeRef = () => {
    let t = next();
    if (t === "unsigned") {
      const base = next();
      if (base === "long" && peek() === "long") {
        next();
        t = "ulonglong";
      } else {
        t = `u${base}`;
      }
    } else if (t === "long" && peek() === "long") {
      next();
      t = "longlong";
    }
    if (t === "sequence" || t === "string") {
      if (peek() !== "<") return { kind: t === "string" ? "string" : "sequence" };
      next();
      if (t === "string") {
        next();
        next();
        return { kind: "string" };
      }
      const elem = typeRef();
      if (peek() === ",") {
        next();
        next();
      }
      next(); // >
      return { kind: "sequence", elem };
    }
    while (peek() === "::") t += next() + next();
    return { kind: "named", name: t };
  };
  const declarator = () => {
    const name = next();
    const dims = [];
    while (peek() === "[") {
      next();
      dims.push(Number(next()));
      next();
    }
    return { name, dims };
  };
  while (i < tokens.length) {
    const t = next();
    if (t === "@") skipAnnotation();
    else if (t === "module") {
      scope.push(next());
      next();
    } else if (t === "}") {
      scope.pop();
      if (peek() === ";") next();
    } else if (t === "enum") {
      const name = [...scope, next()].join("::");
      next();
      const values = [];
      while (peek() !== "}") {
        const v = next();
        if (v === "@") {
          skipAnnotation();
          continue;
        }
        if (v !== ",") values.push(v);
      }
      next();
      if (peek() === ";") next();
      types[name] = { kind: "enum", values };
    } else if (t === "typedef") {
      const ref = typeRef();
      const d = declarator();
      next();
      types[[...scope, d.name].join("::")] = { kind: "typedef", ref, dims: d.dims };
    } else if (t === "struct") {
      const name = [...scope, next()].join("::");
      if (peek() === ";") {
        next();
        continue;
      }
      next();
      const members = [];
      while (peek() !== "}") {
        if (peek() === "@") {
          next();
          skipAnnotation();
          continue;
        }
        const ref = typeRef();
        for (;;) {
          members.push({ ref, ...declarator() });
          if (next() !== ",") break;
        }
      }
      next();
      if (peek() === ";") next();
      types[name] = { kind: "struct", members, scope: [...scope] };
    }
  }
  return types;
}

const PRIMS = {
  boolean: [1, (v, o) => v.getUint8(o) !== 0], octet: [1, (v, o) => v.getUint8(o)],
  char: [1, (v, o) => v.getInt8(o)], int8: [1, (v, o) => v.getInt8(o)], uint8: [1, (v, o) => v.getUint8(o)],
  int16: [2, (v, o, le) => v.getInt16(o, le)], uint16: [2, (v, o, le) => v.getUint16(o, le)],
  short: [2, (v, o, le) => v.getInt16(o, le)], ushort: [2, (v, o, le) => v.getUint16(o, le)],
  int32: [4, (v, o, le) => v.getInt32(o, le)], uint32: [4, (v, o, le) => v.getUint32(o, le)],
  long: [4, (v, o, le) => v.getInt32(o, le)], ulong: [4, (v, o, le) => v.getUint32(o, le)],
  int64: [8, (v, o, le) => Number(v.getBigInt64(o, le))], uint64: [8, (v, o, le) => Number(v.getBigUint64(o, le))],
  longlong: [8, (v, o, le) => Number(v.getBigInt64(o, le))], ulonglong: [8, (v, o, le) => Number(v.getBigUint64(o, le))],
  float: [4, (v, o, le) => v.getFloat32(o, le)], double: [8, (v, o, le) => v.getFloat64(o, le)],
};

function makeDecoder(types, rootName) {
  const resolve = (name, scope) => {
    for (let s = scope.length; s >= 0; s -= 1) {
      const full = [...scope.slice(0, s), name].join("::");
      if (types[full]) return full;
    }
    return name;
  };
  return (data) => {
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    const le = view.getUint8(1) === 1;
    let pos = 4;
    const align = (n) => {
      pos += (n - ((pos - 4) % n)) % n;
    };
    const readRef = (ref, scope, dims = []) => {
      if (dims.length) {
        const out = [];
        for (let k = 0; k < dims[0]; k += 1) out.push(readRef(ref, scope, dims.slice(1)));
        return out;
      }
      if (ref.kind === "string") {
        align(4);
        const n = view.getUint32(pos, le);
        pos += 4;
        const s = new TextDecoder().decode(bytes.subarray(pos, pos + Math.max(0, n - 1)));
        pos += n;
        return s;
      }
      if (ref.kind === "sequence") {
        align(4);
        const n = view.getUint32(pos, le);
        pos += 4;
        const out = [];
        for (let k = 0; k < n; k += 1) out.push(readRef(ref.elem, scope));
        return out;
      }
      const prim = PRIMS[ref.name];
      if (prim) {
        align(prim[0]);
        const v = prim[1](view, pos, le);
        pos += prim[0];
        return v;
      }
      const full = resolve(ref.name, scope);
      const t = types[full];
      if (!t) throw new Error(`unknown type ${ref.name}`);
      if (t.kind === "typedef") return readRef(t.ref, full.split("::").slice(0, -1), t.dims);
      if (t.kind === "enum") {
        align(4);
        const v = view.getUint32(pos, le);
        pos += 4;
        return t.values[v] ?? v;
      }
      const obj = {};
      for (const m of t.members) obj[m.name] = readRef(m.ref, t.scope, m.dims);
      return obj;
    };
    return readRef({ kind: "named", name: rootName }, []);
  };
}


if (typeof module !== "undefined") module.exports = { parseIdl, makeDecoder };
