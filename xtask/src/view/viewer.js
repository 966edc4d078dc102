// The 3D view of one scene, shared by the pages of `cargo xtask view` (template.html) and the
// exploration's report.html (xtask/src/explore/report.html): `mountScene(data, state)` draws the
// scene `data` (workspace_sweep::scene::Scene as JSON) into the elements of viewer-panels.html
// and fills `state` with what the browser test reads (the counts, the pose shown, whether the
// first frame is drawn, `setPose`). Mounting again replaces the view shown (its WebGL context
// is released).
"use strict";
window.mountScene = (function () {
  let current = null;
  window.addEventListener("resize", () => { if (current) current.resize(); });
  return function mountScene(data, state) {
    if (current) { current.dispose(); current = null; }
    state.timings = state.timings || { start: performance.now() };
    state.renders = 0; state.ready = false; state.pose = 0; state.meshes = 0; state.metric = 0;
    let axisLabels = [];
    const KIND = {
      leg: ["leg", 0x4f7cac], actuator_housing: ["actuator housing", 0x5b6770], actuator_rod: ["actuator rod", 0xc9ced6],
      plate: ["plate", 0xd9a441], joint: ["joint", 0x2e8b57], link: ["link", 0x8c6bb1], torso: ["torso", 0xe8c4a8],
      human_reference: ["human reference", 0xd6604d], path: ["path", 0x1f9bcf], tool: ["tool / hand", 0x6a3d9a],
    };
    const HIT = 0xe31a1c;
    const host = document.getElementById("view");
    const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(host.clientWidth, host.clientHeight);
    host.textContent = "";
    host.appendChild(renderer.domElement);
    state.timings.context = performance.now();
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xf4f5f7);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x8890a0, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    scene.add(sun);
    const up = new THREE.Vector3().fromArray(data.up);
    const camera = new THREE.PerspectiveCamera(40, host.clientWidth / host.clientHeight, 1e-4, 1e6);
    camera.up.copy(up);

    const unitCylinder = new THREE.CylinderGeometry(1, 1, 1, 32);
    const unitSphere = new THREE.SphereGeometry(1, 24, 16);
    const materials = {};
    function material(kind, hit) {
      const key = kind + (hit ? "!" : "");
      if (!materials[key]) {
        const colour = hit ? HIT : (KIND[kind] || ["", 0x999999])[1];
        const opacity = { torso: 0.45, human_reference: 0.5, plate: 0.6 }[kind] || 1;
        // Lambert shading: the cheapest lit shader to compile, which matters on a software renderer.
        materials[key] = new THREE.MeshLambertMaterial({
          color: colour, transparent: opacity < 1, opacity, depthWrite: opacity === 1,
          emissive: hit ? 0x550000 : 0x000000,
        });
      }
      return materials[key];
    }
    const Y = new THREE.Vector3(0, 1, 0);
    function along(mesh, a, b, sx, sz) {
      const pa = new THREE.Vector3().fromArray(a), pb = new THREE.Vector3().fromArray(b);
      const d = pb.clone().sub(pa);
      mesh.position.copy(pa).add(pb).multiplyScalar(0.5);
      mesh.quaternion.setFromUnitVectors(Y, d.clone().normalize());
      mesh.scale.set(sx, d.length(), sz);
    }
    function meshOf(shape, mat) {
      let m;
      switch (shape.type) {
        case "cylinder":
          m = new THREE.Mesh(unitCylinder, mat); along(m, shape.a, shape.b, shape.radius, shape.radius); break;
        case "elliptic_cylinder": {
          m = new THREE.Mesh(unitCylinder, mat);
          const pa = new THREE.Vector3().fromArray(shape.a), pb = new THREE.Vector3().fromArray(shape.b);
          const axis = pb.clone().sub(pa), len = axis.length();
          axis.normalize();
          const x = new THREE.Vector3().fromArray(shape.x_axis), z = x.clone().cross(axis);
          const basis = new THREE.Matrix4().makeBasis(x, axis, z);
          m.quaternion.setFromRotationMatrix(basis);
          m.position.copy(pa).add(pb).multiplyScalar(0.5);
          m.scale.set(shape.semi_x, len, shape.semi_y);
          break;
        }
        case "sphere":
          m = new THREE.Mesh(unitSphere, mat); m.position.fromArray(shape.centre); m.scale.setScalar(shape.radius); break;
        case "disc": {
          m = new THREE.Mesh(unitCylinder, mat);
          m.position.fromArray(shape.centre);
          m.quaternion.setFromUnitVectors(Y, new THREE.Vector3().fromArray(shape.normal));
          m.scale.set(shape.radius, shape.thickness, shape.radius);
          break;
        }
        case "polyline": {
          const curve = new THREE.CatmullRomCurve3(shape.points.map(p => new THREE.Vector3().fromArray(p)));
          m = new THREE.Mesh(new THREE.TubeGeometry(curve, Math.max(8, shape.points.length * 2), shape.radius, 8, false), mat);
          m.userData.ownGeometry = true;
          break;
        }
        default:
          throw new Error("unknown shape type " + shape.type);
      }
      return m;
    }

    const mechanism = new THREE.Group();
    scene.add(mechanism);
    let poseIndex = 0;
    function showPose(i) {
      poseIndex = Math.max(0, Math.min(data.poses.length - 1, i | 0));
      for (const child of mechanism.children.slice()) {
        if (child.userData.ownGeometry) child.geometry.dispose();
        mechanism.remove(child);
      }
      const pose = data.poses[poseIndex];
      const hit = new Set(pose.colliding);
      pose.shapes.forEach((shape, k) => {
        const m = meshOf(shape, material(data.parts[k].kind, hit.has(k)));
        m.name = data.parts[k].name;
        mechanism.add(m);
      });
      document.getElementById("posename").textContent = pose.name;
      document.getElementById("poseindex").textContent = "(" + (poseIndex + 1) + " of " + data.poses.length + ")";
      document.getElementById("slider").value = String(poseIndex);
      const table = document.getElementById("numbers");
      table.textContent = "";
      for (const n of pose.numbers) {
        const row = table.insertRow();
        row.insertCell().textContent = n.name;
        const v = row.insertCell(); v.className = "v"; v.textContent = format(n.value);
        row.insertCell().textContent = n.unit;
      }
      const names = pose.colliding.map(k => data.parts[k].name);
      const col = document.getElementById("collisions");
      col.textContent = names.length ? "colliding: " + names.join(", ") : "no part in collision";
      col.className = names.length ? "hit" : "";
      state.pose = poseIndex;
      state.meshes = mechanism.children.length;
      render();
    }
    function format(v) {
      const a = Math.abs(v);
      if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(3);
      return v.toPrecision(4).replace(/\.?0+$/, "");
    }

    // The workspace cloud, coloured by the chosen metric (viridis).
    const VIRIDIS = [[68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142], [31, 158, 137],
      [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37]];
    function viridis(t) {
      t = Math.max(0, Math.min(1, isFinite(t) ? t : 0)) * (VIRIDIS.length - 1);
      const i = Math.min(VIRIDIS.length - 2, Math.floor(t)), f = t - i;
      return VIRIDIS[i].map((c, k) => (c + f * (VIRIDIS[i + 1][k] - c)) / 255);
    }
    let cloudPoints = null;
    const cloud = data.clouds[0];
    function colourCloud(mi) {
      const metric = cloud.metrics[mi];
      const span = metric.max - metric.min;
      const colours = new Float32Array(cloud.points.length * 3);
      metric.values.forEach((v, k) => { colours.set(viridis(span > 0 ? (v - metric.min) / span : 0.5), 3 * k); });
      cloudPoints.geometry.setAttribute("color", new THREE.BufferAttribute(colours, 3));
      const bar = document.getElementById("scale").getContext("2d");
      for (let x = 0; x < 256; x++) {
        const c = viridis(x / 255).map(v => Math.round(v * 255));
        bar.fillStyle = "rgb(" + c.join(",") + ")";
        bar.fillRect(x, 0, 1, 12);
      }
      document.getElementById("scalemin").textContent = format(metric.min);
      document.getElementById("scalemax").textContent = format(metric.max);
      document.getElementById("scaleunit").textContent = metric.name + " (" + metric.unit + ")";
      state.metric = mi;
      render();
    }

    // Frame the mechanism (first pose) and the cloud; axes of a round length.
    const box = new THREE.Box3();
    function frameView() {
      showPose(0);
      // Framed on the mechanism; the cloud may reach past the frame (zoom out to see it whole).
      box.setFromObject(mechanism);
      const size = box.getSize(new THREE.Vector3()).length() || 1;
      const centre = box.getCenter(new THREE.Vector3());
      // Looking at the mechanism from the front-right, level with its middle, up drawn upwards.
      let side;
      if (data.view_from) {
        side = new THREE.Vector3().fromArray(data.view_from);
      } else {
        side = Math.abs(up.z) > 0.9 ? new THREE.Vector3(1, -1.4, 0) : new THREE.Vector3(1.2, 0.8, 1.6);
        side.addScaledVector(up, -side.dot(up)).normalize().addScaledVector(up, 0.45).normalize();
      }
      camera.position.copy(centre).addScaledVector(side, 1.6 * size);
      camera.near = size / 1000; camera.far = size * 100; camera.updateProjectionMatrix();
      controls.target.copy(centre);
      controls.update();
      sun.position.copy(camera.position).addScaledVector(up, size);
      return size;
    }
    const controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.addEventListener("change", render);
    const size = frameView();
    state.timings.framed = performance.now();
    const axisLength = Math.pow(10, Math.floor(Math.log10(size / 3)));
    const axisLength2 = size / 3 >= 5 * axisLength ? 5 * axisLength : size / 3 >= 2 * axisLength ? 2 * axisLength : axisLength;
    const axes = new THREE.AxesHelper(axisLength2);
    scene.add(axes);
    const labelHost = document.getElementById("labels");
    labelHost.textContent = "";
    axisLabels = ["x", "y", "z"].map((name, k) => {
      const el = document.createElement("div");
      el.className = "axis-label";
      el.textContent = name + " " + format(axisLength2) + " " + data.length_unit;
      labelHost.appendChild(el);
      const tip = new THREE.Vector3(); tip.setComponent(k, axisLength2 * 1.08);
      return [el, tip];
    });

    if (cloud) {
      const g = new THREE.BufferGeometry();
      g.setAttribute("position", new THREE.Float32BufferAttribute(cloud.points.flat(), 3));
      cloudPoints = new THREE.Points(g, new THREE.PointsMaterial({ size: size / 220, vertexColors: true, sizeAttenuation: true, transparent: true, opacity: 0.75, depthWrite: false }));
      scene.add(cloudPoints);
      document.getElementById("cloudname").textContent = cloud.name + " (" + cloud.points.length + " points)";
      document.getElementById("cloudpanel").hidden = false;
      const select = document.getElementById("metric");
      select.textContent = "";
      cloud.metrics.forEach((m, k) => { const o = document.createElement("option"); o.value = String(k); o.textContent = m.name + " (" + m.unit + ")"; select.appendChild(o); });
      select.onchange = () => colourCloud(+select.value);
      document.getElementById("showcloud").checked = true;
      document.getElementById("showcloud").onchange = e => { cloudPoints.visible = e.target.checked; render(); };
    } else {
      document.getElementById("cloudpanel").hidden = true;
    }

    document.getElementById("title").textContent = data.title;
    document.getElementById("units").textContent = "lengths in " + data.length_unit + "; axes: x red, y green, z blue";
    const legend = document.getElementById("legend");
    legend.textContent = "";
    const kinds = [...new Set(data.parts.map(p => p.kind))];
    for (const k of kinds.concat(["_hit"])) {
      const row = document.createElement("div");
      const sw = document.createElement("span"); sw.className = "swatch";
      const colour = k === "_hit" ? HIT : (KIND[k] || ["", 0x999999])[1];
      sw.style.background = "#" + colour.toString(16).padStart(6, "0");
      row.appendChild(sw);
      row.appendChild(document.createTextNode(k === "_hit" ? "in collision" : (KIND[k] || [k])[0]));
      legend.appendChild(row);
    }
    const slider = document.getElementById("slider");
    slider.max = String(data.poses.length - 1);
    slider.oninput = () => showPose(+slider.value);
    let timer = null;
    const play = document.getElementById("play");
    play.hidden = !data.animated;
    play.textContent = "play";
    play.onclick = () => {
      if (timer) { clearInterval(timer); timer = null; play.textContent = "play"; return; }
      play.textContent = "pause";
      timer = setInterval(() => showPose((poseIndex + 1) % data.poses.length), 120);
    };
    current = {
      resize() {
        camera.aspect = host.clientWidth / host.clientHeight; camera.updateProjectionMatrix();
        renderer.setSize(host.clientWidth, host.clientHeight); render();
      },
      dispose() {
        if (timer) clearInterval(timer);
        controls.dispose();
        renderer.dispose();
        renderer.forceContextLoss();
      },
    };

    function render() {
      renderer.render(scene, camera);
      const w = host.clientWidth, h = host.clientHeight;
      for (const [el, tip] of axisLabels) {
        const p = tip.clone().project(camera);
        el.style.left = ((p.x + 1) / 2 * w) + "px";
        el.style.top = ((1 - p.y) / 2 * h) + "px";
        el.hidden = p.z > 1;
      }
      state.renders += 1;
    }
    if (cloud) colourCloud(0);
    state.timings.built = performance.now();
    // The first frame, once everything is in place (the calls above drew nothing).
    state.live = true;
    render();
    state.timings.rendered = performance.now();
    state.parts = data.parts.length;
    state.poses = data.poses.length;
    state.cloudPoints = cloud ? cloud.points.length : 0;
    state.setPose = showPose;
    state.readyMs = performance.now();
    state.ready = true;
  };
})();
