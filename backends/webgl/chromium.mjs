// backends/webgl/chromium.mjs: the one set of flags ohref starts headless Chromium with (run.mjs,
// check_report.mjs): the real binary (/usr/lib/chromium/chromium, or $OHREF_CHROMIUM), not the
// /usr/bin/chromium wrapper, which adds flags from /etc/chromium.d; WebGL on SwiftShader; nothing
// that reaches the network.
export const kChromiumArgs = [
  '--headless=new', '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic',
];

export const chromiumPath = process.env.OHREF_CHROMIUM ?? '/usr/lib/chromium/chromium';
