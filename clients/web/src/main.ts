import "./styles.css";
import { App } from "./ui/app";

const app = new App(document.getElementById("app")!);
void app.start();
