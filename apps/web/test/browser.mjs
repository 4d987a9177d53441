// Debian's Chromium, headless, driven by puppeteer-core (the full puppeteer package would download
// a browser of its own). WebGL runs on SwiftShader, Chromium's software renderer. The background
// services are off: this machine's network is closed and they would only fail.
// { webgl: false }: --disable-gpu and no software renderer, so that there is no WebGL context at
// all, as for a user whose GPU is blocklisted.
import puppeteer from 'puppeteer-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

export async function launchBrowser({ webgl = true } = {}) {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'ltmc-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    userDataDir: profile,
    args: ['--no-sandbox', '--disable-gpu-sandbox',
           ...(webgl ? ['--use-angle=swiftshader', '--enable-unsafe-swiftshader'] : ['--disable-gpu', '--disable-software-rasterizer']),
           '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update',
           '--disable-sync', '--disable-extensions', '--disable-default-apps', '--mute-audio',
           '--disable-background-timer-throttling', '--disable-renderer-backgrounding'],
  });
  const close = async () => {
    await browser.close();
    fs.rmSync(profile, { recursive: true, force: true });
  };
  return { browser, close };
}
